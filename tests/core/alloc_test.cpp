// Zero allocations in the controller step: this binary replaces the global
// operator new/delete (every form) and, on glibc without sanitizers, malloc
// and friends with counting versions, then runs 100,000 controller steps.
// Its own executable, so the replacement affects nothing else.
#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdlib>
#include <new>

#include "core/scenario.hpp"
#include "rprime/core/controller.hpp"
#include "rprime/core/interpolating_agent.hpp"
#include "rprime/core/policy_image.hpp"

#if defined(__GNUC__) && !defined(__clang__)
// The replacements below pair operator new with free() by design.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

namespace {
std::size_t g_allocations = 0;  // single-threaded test binary

void* counted(std::size_t n) {
  ++g_allocations;
  return std::malloc(n == 0 ? 1 : n);
}
}  // namespace

void* operator new(std::size_t n) {
  void* p = counted(n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__clang__)
// glibc: count every malloc-family call too (the controller must make none).
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
std::size_t g_malloc_calls = 0;
void* malloc(std::size_t n) {
  ++g_malloc_calls;
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t m) {
  ++g_malloc_calls;
  return __libc_calloc(n, m);
}
void* realloc(void* p, std::size_t n) {
  ++g_malloc_calls;
  return __libc_realloc(p, n);
}
}
#define RPRIME_COUNTS_MALLOC 1
#else
namespace {
std::size_t g_malloc_calls = 0;
}
#define RPRIME_COUNTS_MALLOC 0
#endif

using namespace rprime;
using namespace rprime::core;

namespace {
paper_controller g_ctrl;
fuzzy_paper_controller g_fuzzy;
std::uint8_t g_image[image_size_max<three_signal_encoder>()];
}  // namespace

TEST_CASE("the counting allocator works (the test can fail)", "[core][alloc]") {
  const std::size_t before = g_allocations;
  int* p = new int(3);
  const std::size_t after = g_allocations;
  delete p;
  CHECK(after == before + 1);
#if RPRIME_COUNTS_MALLOC
  const std::size_t m0 = g_malloc_calls;
  void* volatile q = std::malloc(16);
  std::free(q);
  CHECK(g_malloc_calls > m0);
#endif
}

TEST_CASE("100,000 controller steps allocate nothing", "[core][alloc]") {
  g_ctrl.reset();
  agent_config cfg;
  cfg.seed = 5;
  REQUIRE(g_ctrl.configure(cfg) == status::ok);
  test::toy_world w(77);
  const std::size_t news_before = g_allocations;
  const std::size_t mallocs_before = g_malloc_calls;
  for (int i = 0; i < 100000; ++i) {
    const observation o = w.observe();
    action a{};
    switch (i % 10) {
      case 0: a = g_ctrl.teach_step(o, test::toy_world::teacher(o)); break;
      case 1: a = g_ctrl.eval_step(o); break;
      default: a = g_ctrl.learn_step(o); break;
    }
    w.apply(a);
    if (i % 25000 == 0) {
      (void)save_image(g_ctrl, static_cast<std::uint32_t>(i), g_image, sizeof g_image);
      (void)load_image(g_ctrl, g_image, sizeof g_image);
    }
  }
  const std::size_t news = g_allocations - news_before;
  const std::size_t mallocs = g_malloc_calls - mallocs_before;
  CHECK(news == 0);
  CHECK(mallocs == 0);
  CHECK(g_ctrl.counters().steps == 100000);
}

TEST_CASE("100,000 steps of every learning variant allocate nothing", "[core][alloc]") {
  const algorithm algos[] = {algorithm::r, algorithm::rprime, algorithm::q,
                             algorithm::qprime, algorithm::diffq, algorithm::diffqprime};
  const std::size_t news_before = g_allocations;
  const std::size_t mallocs_before = g_malloc_calls;
  test::toy_world w(78);
  for (int i = 0; i < 100000; ++i) {
    if (i % 10000 == 0) {  // a new variant every 10,000 steps: interpolated, pruned, φ^k, ρ0, annealed
      agent_config cfg;
      cfg.algo = algos[(i / 10000) % 6];
      cfg.interpolate = true;
      cfg.prune = static_cast<std::uint8_t>((i / 10000) % 3 == 0 ? 4 : 0);
      cfg.phi_power = static_cast<std::uint8_t>(1 + (i / 10000) % 4);
      cfg.rho_init = q16::from_int(10);
      cfg.beta_anneal = 500;
      g_fuzzy.reset();
      REQUIRE(g_fuzzy.configure(cfg) == status::ok);
      REQUIRE(g_ctrl.configure(cfg) == status::ok);
    }
    const observation o = w.observe();
    const action a = i % 10 == 0 ? g_fuzzy.teach_step(o, test::toy_world::teacher(o)) : g_fuzzy.learn_step(o);
    (void)g_ctrl.learn_step(o);  // the crisp step of the same variant
    w.apply(a);
    if (i % 25000 == 0) {
      (void)save_image(g_fuzzy, static_cast<std::uint32_t>(i), g_image, sizeof g_image);
      (void)load_image(g_fuzzy, g_image, sizeof g_image);
    }
  }
  CHECK(g_allocations - news_before == 0);
  CHECK(g_malloc_calls - mallocs_before == 0);
  CHECK(g_fuzzy.counters().steps == 10000);
}
