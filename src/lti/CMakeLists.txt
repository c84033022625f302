maglev_layer(lti DEPS maglev::core)
