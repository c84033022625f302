maglev_layer(sim DEPS core realtime TEST_DEPS lti test_support)
