maglev_layer(mateq DEPS maglev::lti EXTERNAL LAPACK::LAPACK)
