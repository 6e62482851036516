// open_robot_link(): the one place that knows every backend.
#include "rprime/host/robot_link.hpp"

#include "rprime/host/can_link.hpp"
#include "rprime/host/psos_link.hpp"
#include "rprime/experiment/reflex_link.hpp"
#include "rprime/experiment/sim_link.hpp"

namespace rprime::host {

std::unique_ptr<robot_link> open_robot_link(const link_options& o, std::string& error) {
  int chosen = (o.serial.empty() ? 0 : 1) + (o.tcp.empty() ? 0 : 1) + (o.can.empty() ? 0 : 1);
  if (chosen > 1) {
    error = "choose one robot: --serial, --tcp and --can are mutually exclusive";
    return nullptr;
  }
  if (chosen == 1 && (o.world != link_options{}.world || !o.robot.empty() || o.noise_fraction >= 0.0)) {
    error = "--world, --robot and --noise set up the simulator: they do nothing with --serial, --tcp or --can";
    return nullptr;
  }
  std::unique_ptr<robot_link> link;
  if (!o.serial.empty() || !o.tcp.empty()) {
    psos_link_options po;
    po.reconnect_s = o.give_up_s;
    link = open_psos_link(o, error, po);
  } else if (!o.can.empty()) {
    can_link_options co;
    co.reconnect_s = o.give_up_s;
    link = open_can_link(o, error, co);
  } else {
    link = open_sim_link(o, error);
  }
  if (link && o.safety_reflex) link = std::make_unique<reflex_link>(std::move(link));
  return link;
}

}  // namespace rprime::host
