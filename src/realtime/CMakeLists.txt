maglev_layer(realtime DEPS core lti mateq EXTERNAL Threads::Threads)
