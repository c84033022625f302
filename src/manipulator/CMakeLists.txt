maglev_layer(manipulator DEPS maglev::realtime EXTERNAL tomlplusplus::tomlplusplus)
