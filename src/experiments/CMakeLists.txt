maglev_layer(experiments DEPS maglev::sim EXTERNAL PkgConfig::PLPLOT)
