// ThreadSanitizer's suppressions for view_test (used only in a TSan build).
//
// Debian's cpp-httplib is a shared library (libcpp-httplib.so) that is not
// built with TSan: TSan sees the memory calls it makes (operator new,
// memcmp, ...) through its interceptors but not the synchronisation around
// them (its thread pool's locks are seen; the guards of its function-local
// statics are not), and reports the first concurrent uses of those
// statics as races. `called_from_lib` ignores the interceptor calls made
// from that library only; rprime's own code (the handlers, the stream
// provider, the publisher), which is instrumented, is still checked.
#if defined(__SANITIZE_THREAD__)
#define RPRIME_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define RPRIME_TSAN 1
#endif
#endif

#ifdef RPRIME_TSAN
// Read by the TSan runtime at start-up.
extern "C" const char* __tsan_default_suppressions();  // NOLINT(bugprone-reserved-identifier,readability-identifier-naming)
extern "C" const char* __tsan_default_suppressions() {  // NOLINT(bugprone-reserved-identifier,readability-identifier-naming)
  return "called_from_lib:libcpp-httplib.so\n";
}
#endif
