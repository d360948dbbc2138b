// Mesa leaks a little at unload (ENGINEERING.md): GL tests run with detect_leaks=0 under
// AddressSanitizer. The hook is only read by the sanitizer runtime.
extern "C" const char* __asan_default_options();
extern "C" const char* __asan_default_options() { return "detect_leaks=0"; }
