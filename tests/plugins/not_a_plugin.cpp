// A shared library without hydroarc's entry points: the program must refuse it.
extern "C" int some_function() { return 42; }
