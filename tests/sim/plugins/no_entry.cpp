// A shared library that is not a wmsim plugin.
extern "C" __attribute__((visibility("default"))) int not_a_plugin() { return 0; }
