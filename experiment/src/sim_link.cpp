#include "rprime/experiment/sim_link.hpp"

#include <utility>

#include "rprime/sim/sim_hal.hpp"
#include "rprime/sim/simulator.hpp"

namespace rprime::experiment {
namespace {

class sim_link final : public robot_link {
 public:
  explicit sim_link(std::unique_ptr<sim::simulator> s) : sim_(std::move(s)), hal_(*sim_) {}
  ~sim_link() override { close(); }
  sim_link(const sim_link&) = delete;  // owns a descriptor
  sim_link& operator=(const sim_link&) = delete;

  hal::sonar& sonar() override { return hal_.sonar(); }
  hal::motor& motor() override { return hal_.motor(); }
  hal::bump& bump() override { return hal_.bump(); }
  const hal::clock& clock() const override { return hal_.clock(); }
  control::action_profile actions() const override { return sim_->robot().actions; }

  core::status next_period() override {
    if (closed_) return core::status::link_down;
    (void)hal_.poll();  // in-process: the next period, always a new cycle
    return core::status::ok;
  }
  void close() override {
    if (closed_) return;
    (void)hal_.close();
    closed_ = true;
  }
  std::string describe() const override {
    return "simulator: world '" + sim_->get_world().name + "', robot '" + sim_->robot().name + "'";
  }
  sim::simulator* simulator() override { return sim_.get(); }

 private:
  std::unique_ptr<sim::simulator> sim_;
  sim::sim_hal hal_;
  bool closed_ = false;
};

}  // namespace

posix::result<void> load_sim_setup(const link_options& o, sim::world& w, sim::robot_config& r) {
  sim::load_options lo;
  lo.allow_outside_includes = o.allow_outside_includes;
  auto world = sim::open_world(o.world, lo);
  if (!world) return posix::error{"--world " + o.world + ": " + world.error().to_string()};
  w = std::move(world).value();
  if (!o.robot.empty()) {
    auto robot = sim::open_robot(o.robot);
    if (!robot) return posix::error{"--robot " + o.robot + ": " + robot.error().to_string()};
    r = std::move(robot).value();
  } else {
    r = sim::robot_config{};
  }
  if (o.noise_fraction >= 0.0) r.sonar.noise_fraction = o.noise_fraction;
  const std::string problem = sim::simulator::check(w, r);
  if (!problem.empty()) return posix::error{"world '" + w.name + "' with robot '" + r.name + "': " + problem};
  return {};
}

posix::result<std::unique_ptr<robot_link>> make_sim_link(const sim::world& w, const sim::robot_config& r,
                                                         std::uint64_t seed) {
  auto made = sim::make_simulator(w, r, seed);  // std::bad_alloc: the program's entry point reports it
  if (!made) return posix::error{"simulator: " + made.error().message};
  auto link = std::make_unique<sim_link>(std::move(made).value());
  if (std::string why = sim::describe_unplaceable(*link->simulator()); !why.empty()) {
    return posix::error{std::move(why)};
  }
  return std::unique_ptr<robot_link>(std::move(link));
}

posix::result<std::unique_ptr<robot_link>> open_sim_link(const link_options& o) {
  sim::world w;
  sim::robot_config r;
  if (auto loaded = load_sim_setup(o, w, r); !loaded) return loaded.error();
  return make_sim_link(w, r, o.seed);
}

}  // namespace rprime::experiment
