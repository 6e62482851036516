// A simulator in a 10 m x 10 m empty room, and an in-memory duplex pipe.
#pragma once

#include <deque>
#include <memory>

#include "rprime/hal/byte_stream.hpp"
#include "rprime/sim/simulator.hpp"

namespace rprime::psos::test {

inline std::unique_ptr<sim::simulator> make_room_sim() {
  sim::world w;
  w.name = "room";
  const sim::vec2 c[4] = {{0, 0}, {10000, 0}, {10000, 10000}, {0, 10000}};
  for (int i = 0; i < 4; ++i) (void)w.add_segment({c[i], c[(i + 1) % 4]});
  auto s = std::make_unique<sim::simulator>(w, sim::robot_config{}, 7);
  (void)s->set_pose(5000, 5000, 0);
  return s;
}

// Both ends of an in-memory byte pipe (unbounded, never fails unless cut).
struct duplex {
  std::deque<std::uint8_t> a_to_b, b_to_a;
  bool cut = false;

  class end final : public hal::byte_stream {
   public:
    end(duplex& d, bool is_a) : d_(d), a_(is_a) {}

   private:
    core::result<std::size_t> do_write(const std::uint8_t* p, std::size_t n) override {
      if (d_.cut) return core::status::link_down;
      auto& q = a_ ? d_.a_to_b : d_.b_to_a;
      q.insert(q.end(), p, p + n);
      return n;
    }
    core::result<std::size_t> do_read(std::uint8_t* p, std::size_t n) override {
      if (d_.cut) return core::status::link_down;
      auto& q = a_ ? d_.b_to_a : d_.a_to_b;
      std::size_t k = 0;
      while (k < n && !q.empty()) {
        p[k++] = q.front();
        q.pop_front();
      }
      return k;
    }
    duplex& d_;
    bool a_;
  };
  end a{*this, true};
  end b{*this, false};
};

}  // namespace rprime::psos::test
