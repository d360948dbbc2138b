// Mesa leaks a little at unload (ENGINEERING.md): GL tests run with detect_leaks=0 under
// AddressSanitizer. The hook is only read by the sanitizer runtime.
// The sanitizer runtime's hook has this reserved name by definition.
extern "C" const char* __asan_default_options();   // NOLINT(bugprone-reserved-identifier)
extern "C" const char* __asan_default_options() {  // NOLINT(bugprone-reserved-identifier)
    return "detect_leaks=0";
}
