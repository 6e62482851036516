// open_robot_link(): the one place that knows every backend.
#include "rprime/host/robot_link.hpp"

#include "rprime/host/can_link.hpp"
#include "rprime/host/psos_link.hpp"
#include "rprime/experiment/reflex_link.hpp"
#include "rprime/experiment/sim_link.hpp"

namespace rprime::host {

posix::result<std::unique_ptr<experiment::robot_link>> open_robot_link(const experiment::link_options& o) {
  int chosen = (o.serial.empty() ? 0 : 1) + (o.tcp.empty() ? 0 : 1) + (o.can.empty() ? 0 : 1);
  if (chosen > 1) return posix::error{"choose one robot: --serial, --tcp and --can are mutually exclusive"};
  if (chosen == 1 && (o.world != experiment::link_options{}.world || !o.robot.empty() || o.noise_fraction >= 0.0)) {
    return posix::error{
        "--world, --robot and --noise set up the simulator: they do nothing with --serial, --tcp or --can"};
  }
  auto opened = [&]() {
    if (!o.serial.empty() || !o.tcp.empty()) {
      psos_link_options po;
      po.reconnect_s = o.give_up_s;
      return open_psos_link(o, po);
    }
    if (!o.can.empty()) {
      can_link_options co;
      co.reconnect_s = o.give_up_s;
      return open_can_link(o, co);
    }
    return experiment::open_sim_link(o);
  }();
  if (!opened) return opened;
  std::unique_ptr<experiment::robot_link> link = std::move(opened).value();
  if (o.safety_reflex) link = std::make_unique<experiment::reflex_link>(std::move(link));
  return link;
}

}  // namespace rprime::host
