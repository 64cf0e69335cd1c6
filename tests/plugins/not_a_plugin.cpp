// A shared library without hydroarc's entry points: the program must refuse it.
extern "C" __attribute__((visibility("default"))) int some_function() { return 42; }
