maglev_layer(lti DEPS core)
