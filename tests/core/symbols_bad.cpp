// Deliberately breaks every rule check-core-symbols enforces, so the
// core_symbols_detects_heap ctest can prove the check is not vacuous.
#include <cstdlib>
#include <new>
#include <stdexcept>

int* rprime_symbols_bad_new() { return new int(1); }
void* rprime_symbols_bad_malloc(std::size_t n) { return std::malloc(n); }
void rprime_symbols_bad_throw() { throw std::runtime_error("x"); }
