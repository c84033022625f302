maglev_layer(experiments DEPS core lti manipulator realtime sim EXTERNAL PkgConfig::PLPLOT Threads::Threads)
