maglev_layer(realtime DEPS maglev::synthesis EXTERNAL Threads::Threads)
