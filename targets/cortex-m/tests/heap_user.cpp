// Must NOT link as a heap-free program (rprime_cortex_m_program): it
// allocates. The test cortex_m:heap-use-fails-to-link builds it on purpose.
#include <cstdlib>

int main() {
  void* volatile p = std::malloc(16);  // NOLINT(cppcoreguidelines-no-malloc): the point of this test
  std::free(p);                       // NOLINT(cppcoreguidelines-no-malloc): see above
  return 0;
}
