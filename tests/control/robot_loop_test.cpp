// control::robot_loop over a scripted hal::robot: one tick per new cycle,
// the flush after it, the episode ended by a link loss, and shut_down.
#include <catch2/catch.hpp>

#include "fakes/fake_hal.hpp"
#include "rprime/control/robot_loop.hpp"
#include "rprime/core/controller.hpp"

using namespace rprime;
using namespace rprime::core;

namespace {

hal::poll_result cycle() {
  hal::poll_result r;
  r.new_cycle = true;
  return r;
}

hal::poll_result lost() {
  hal::poll_result r;
  r.link_lost = true;
  return r;
}

struct rig {
  fakes::manual_clock clock{1000};
  fakes::fake_robot robot{clock};
  paper_controller ctrl;
  control::robot_loop<paper_controller> loop{ctrl, robot};

  rig() { robot.sonar_ring.set_all(3000); }
};

}  // namespace

TEST_CASE("robot_loop ticks once per new cycle and flushes after each tick", "[control][robot_loop]") {
  rig r;
  CHECK(r.loop.run_once() == control::pass::idle);  // nothing new: no read, no command
  CHECK(r.robot.sonar_ring.reads == 0);
  CHECK(r.robot.drive.log.empty());
  CHECK(r.robot.flushes == 0);

  r.robot.polls = {cycle(), {}, cycle()};
  CHECK(r.loop.run_once() == control::pass::stepped);
  CHECK(r.robot.drive.log.size() == 1);
  CHECK(r.robot.flushes == 1);
  CHECK(r.loop.run_once() == control::pass::idle);
  CHECK(r.robot.drive.log.size() == 1);
  CHECK(r.loop.run_once(control::tick_mode::eval) == control::pass::stepped);
  CHECK(r.loop.control_loop().last().step.kind == step_kind::eval);
  CHECK(r.robot.flushes == 2);
  CHECK(r.robot.polled == 4);
  CHECK(r.loop.counters().cycles == 2);
  CHECK(r.loop.counters().steps == 2);
  CHECK(r.loop.counters().step_failures == 0);
  // The command is the action's velocity in the loop's profile.
  CHECK(r.robot.drive.last() == control::action_profile{}.of(r.loop.control_loop().last().step.act));
}

TEST_CASE("robot_loop counts a cycle whose tick fails, and drives nothing on it", "[control][robot_loop]") {
  rig r;
  r.robot.sonar_ring.fail_with = status::link_down;
  r.robot.polls = {cycle()};
  CHECK(r.loop.run_once() == control::pass::failed);
  CHECK(r.loop.counters().step_failures == 1);
  CHECK(r.loop.counters().steps == 0);
  CHECK(r.robot.drive.stops() == 1);  // the loop stops once on a failed read
  CHECK(r.robot.drive.last() == hal::velocity{});
}

TEST_CASE("robot_loop ends the episode on a link loss: nothing is learned across it", "[control][robot_loop]") {
  rig r;
  for (int i = 0; i < 5; ++i) r.robot.polls.push_back(cycle());
  for (int i = 0; i < 5; ++i) REQUIRE(r.loop.run_once() == control::pass::stepped);
  const std::uint32_t updates = r.ctrl.counters().updates;
  REQUIRE(updates == 4);  // every step but the first updated its predecessor

  r.robot.polls = {lost()};  // the backend lost the link (and stopped the robot)
  CHECK(r.loop.run_once() == control::pass::idle);
  CHECK(r.loop.counters().link_losses == 1);
  CHECK(r.robot.drive.stops() == 1);  // halted
  CHECK_FALSE(r.loop.control_loop().driving());

  r.robot.polls = {cycle(), cycle()};
  REQUIRE(r.loop.run_once() == control::pass::stepped);
  CHECK(r.ctrl.counters().updates == updates);  // the first step after the loss updates nothing
  REQUIRE(r.loop.run_once() == control::pass::stepped);
  CHECK(r.ctrl.counters().updates == updates + 1);
}

TEST_CASE("robot_loop shut_down stops the motors and closes the robot", "[control][robot_loop]") {
  rig r;
  r.robot.polls = {cycle()};
  REQUIRE(r.loop.run_once() == control::pass::stepped);
  CHECK(r.loop.shut_down(50) == status::ok);
  CHECK(r.robot.closes == 1);
  CHECK(r.robot.drive.stops() == 2);  // the halt, then the close
  CHECK(r.robot.drive.last() == hal::velocity{});
}
