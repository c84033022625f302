maglev_layer(realtime DEPS core lti EXTERNAL Threads::Threads)
