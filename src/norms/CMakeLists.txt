maglev_layer(norms DEPS core lti mateq TEST_DEPS test_support EXTERNAL LAPACK::LAPACK)
