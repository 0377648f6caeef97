// Test library: a shared object without the fathom entry symbol.
extern "C" __attribute__((visibility("default"))) int not_a_fathom_plugin(void) { return 42; }
