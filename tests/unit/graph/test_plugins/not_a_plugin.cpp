// A shared library without the Ambidex entry point.
extern "C" __attribute__((visibility("default"))) int some_function(int x) {
  return x + 1;
}
