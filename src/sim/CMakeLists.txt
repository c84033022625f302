maglev_layer(sim DEPS maglev::manipulator)
