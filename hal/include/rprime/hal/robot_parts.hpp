// hal::robot_parts<Owner>: a hal::robot whose sonar(), bump(), motor() and
// clock() are named member functions of the backend (Owner), so a backend
// writes only what its parts do (read a channel, read the contact state,
// set a velocity, stop) and its link, and none of the forwarding.
//
// Owner derives from hal::robot_parts<Owner> (CRTP), declares
// `friend struct hal::part_access;` and provides, private or not:
//   std::uint8_t sonar_channel_count() const;                     hal::sonar::channel_count
//   core::result<hal::sonar_reading> sonar_read(std::uint8_t ch); hal::sonar::read, ch < count
//   core::result<hal::bump_state> bump_read();                    hal::bump::read
//   core::status motor_set_velocity(hal::velocity cmd);           hal::motor::set_velocity
//   core::status motor_stop();                                    hal::motor::stop
//   const hal::clock& robot_clock() const;                        hal::robot::clock
// each with the contract of the interface function on its right, plus the
// link: do_poll, do_link_up, do_close (and do_flush when it queues).
//
// The parts are also usable alone, by a class that is not a hal::robot but
// presents some of the faces (a supervisor between a loop and the real
// HAL): hal::sonar_part<Owner>, hal::bump_part<Owner> and
// hal::motor_part<Owner> are the sonar, bump and motor whose functions are
// the hooks above; Owner derives from the ones it needs (privately or
// protectedly is enough), declares `friend struct hal::part_access;` and
// provides those parts' hooks.
//
// The parts are bases of Owner, not members: they hold no pointer to
// Owner, and a part's virtual function is Owner's hook (inlined where the
// hook's body is visible). Freestanding: no heap, no exceptions, no RTTI.
// Not copyable.
#pragma once

#include <cstdint>

#include "rprime/core/status.hpp"
#include "rprime/hal/bump.hpp"
#include "rprime/hal/clock.hpp"
#include "rprime/hal/motor.hpp"
#include "rprime/hal/robot.hpp"
#include "rprime/hal/sonar.hpp"

namespace rprime::hal {

// The one way the parts reach their owner's hooks (and the owner from a
// part): an owner declares `friend struct hal::part_access;`.
struct part_access {
  // The Owner that `part`, a base of Owner (one of the parts below),
  // belongs to.
  template <class Owner, class Part>
  static Owner& owner_of(Part& part) { return static_cast<Owner&>(part); }
  // The same, read-only.
  template <class Owner, class Part>
  static const Owner& owner_of(const Part& part) { return static_cast<const Owner&>(part); }

  // owner.sonar_channel_count()
  template <class Owner>
  static std::uint8_t sonar_channel_count(const Owner& owner) { return owner.sonar_channel_count(); }
  // owner.sonar_read(channel)
  template <class Owner>
  static core::result<sonar_reading> sonar_read(Owner& owner, std::uint8_t channel) {
    return owner.sonar_read(channel);
  }
  // owner.bump_read()
  template <class Owner>
  static core::result<bump_state> bump_read(Owner& owner) { return owner.bump_read(); }
  // owner.motor_set_velocity(cmd)
  template <class Owner>
  static core::status motor_set_velocity(Owner& owner, velocity cmd) { return owner.motor_set_velocity(cmd); }
  // owner.motor_stop()
  template <class Owner>
  static core::status motor_stop(Owner& owner) { return owner.motor_stop(); }
  // owner.robot_clock()
  template <class Owner>
  static const clock& robot_clock(const Owner& owner) { return owner.robot_clock(); }
};

// A hal::sonar that is Owner's sonar_channel_count() and sonar_read().
// Owner derives from it (CRTP).
template <class Owner>
class sonar_part : public sonar {
 private:
  std::uint8_t do_channel_count() const override {
    return part_access::sonar_channel_count(part_access::owner_of<Owner>(*this));
  }
  core::result<sonar_reading> do_read(std::uint8_t channel) override {
    return part_access::sonar_read(part_access::owner_of<Owner>(*this), channel);
  }
};

// A hal::bump that is Owner's bump_read(). Owner derives from it (CRTP).
template <class Owner>
class bump_part : public bump {
 private:
  core::result<bump_state> do_read() override { return part_access::bump_read(part_access::owner_of<Owner>(*this)); }
};

// A hal::motor that is Owner's motor_set_velocity() and motor_stop().
// Owner derives from it (CRTP).
template <class Owner>
class motor_part : public motor {
 private:
  core::status do_set_velocity(velocity cmd) override {
    return part_access::motor_set_velocity(part_access::owner_of<Owner>(*this), cmd);
  }
  core::status do_stop() override { return part_access::motor_stop(part_access::owner_of<Owner>(*this)); }
};

// A hal::robot whose sonar(), bump() and motor() are Owner's sonar_*,
// bump_read and motor_* hooks and whose clock() is Owner's robot_clock().
// Use: `class my_robot final : public hal::robot_parts<my_robot>`.
template <class Owner>
class robot_parts : public robot,
                    protected sonar_part<Owner>,
                    protected bump_part<Owner>,
                    protected motor_part<Owner> {
 public:
  // The robot's accessors, not the parts' class names.
  using robot::bump;
  using robot::clock;
  using robot::motor;
  using robot::sonar;

  robot_parts() = default;
  robot_parts(const robot_parts&) = delete;
  robot_parts& operator=(const robot_parts&) = delete;
  robot_parts(robot_parts&&) = delete;
  robot_parts& operator=(robot_parts&&) = delete;
  ~robot_parts() override = default;

 private:
  hal::sonar& do_sonar() final { return *this; }
  hal::bump& do_bump() final { return *this; }
  hal::motor& do_motor() final { return *this; }
  const hal::clock& do_clock() const final { return part_access::robot_clock(static_cast<const Owner&>(*this)); }
};

}  // namespace rprime::hal
