maglev_layer(synthesis DEPS core lti mateq norms TEST_DEPS test_support)
