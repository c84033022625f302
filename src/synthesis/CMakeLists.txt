maglev_layer(synthesis DEPS maglev::norms)
