// The per-step path (command, advance, sense, sim_hal tick and reads) must
// not allocate. This binary counts every global operator new.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <new>

#include "rprime/sim/loader.hpp"
#include "rprime/sim/sim_hal.hpp"

namespace {
std::atomic<long> allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  ++allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++allocations;
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace rprime::sim;

TEST_CASE("stepping the simulator allocates nothing", "[sim][alloc]") {
  for (const char* name : {"corridor", "people", "cluttered"}) {
    INFO("world " << name);
    const long at_load = allocations.load();
    auto w = open_world(name);
    REQUIRE(w.ok());
    REQUIRE(allocations.load() > at_load);  // the counter does see allocations
    robot_config r;
    r.sonar.dropout = 0.05;
    r.sonar.specular = true;
    simulator sim(w.value(), r, 3);
    sim_hal hal(sim);
    const long before = allocations.load();
    for (int i = 0; i < 4000; ++i) {
      std::uint16_t front = 5000;
      for (std::uint8_t c = 2; c <= 4; ++c) front = std::min(front, hal.sonar().read(c).value().range_mm);
      const bool hit = hal.bump().read().value().any();
      (void)hal.motor().set_velocity(sim.robot().actions.of(hit ? rprime::core::action::backward
                                                     : front < 600 ? rprime::core::action::spin_left
                                                                   : rprime::core::action::forward));
      (void)hal.tick();
      (void)sim.sense_ideal();
      (void)sim.people();
      (void)sim.wheels();
    }
    sim.reset(4);
    (void)sim.sample_start_pose();
    CHECK(allocations.load() - before == 0);
    CHECK(sim.time_ms() == 0);
  }
}
