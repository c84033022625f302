maglev_layer(mateq DEPS core TEST_DEPS test_support EXTERNAL LAPACK::LAPACK)
