maglev_layer(norms DEPS maglev::mateq)
