#include "rprime/linux/session.hpp"

#include <cstdio>
#include <vector>

#include "rprime/core/policy_image.hpp"
#include "rprime/posix/files.hpp"

namespace rprime::linux_target {

session::session(hal::byte_stream& stream, const hal::clock& clock, run_mode mode)
    : mode_(mode), ctrl_(std::make_unique<controller_type>()), psos_(std::make_unique<psos::robot>(stream, clock)) {
  loop_ = std::make_unique<control::robot_loop<controller_type>>(*ctrl_, *psos_);
  psos_->link().start();
}

session::session(hal::can_port& port, const hal::clock& clock, run_mode mode)
    : mode_(mode), ctrl_(std::make_unique<controller_type>()), can_(std::make_unique<can::robot>(port, clock)) {
  loop_ = std::make_unique<control::robot_loop<controller_type>>(*ctrl_, *can_);
}

session::~session() = default;

bool session::run_once() {
  return loop_->run_once(mode_ == run_mode::learn ? control::tick_mode::learn : control::tick_mode::eval) ==
         control::pass::stepped;
}

core::status session::shutdown() { return loop_->shut_down(200); }

session_stats session::stats() const {
  const control::cycle_counters& c = loop_->counters();
  return session_stats{c.steps, c.step_failures, c.cycles};
}

const char* session::refused_subclass() const {
  return psos_ && psos_->link().state() == psos::link_state::refused ? psos_->link().robot_subclass() : nullptr;
}

bool session::link_up() const { return psos_ ? psos_->link_up() : can_->link_up(); }

std::string session::link_summary() const {
  char buf[256];
  if (psos_) {
    const auto& st = psos_->link().stats();
    std::snprintf(buf, sizeof buf, "psos %s: sips %u connects %u losses %u rejected %u", to_string(psos_->link().state()),
                  static_cast<unsigned>(st.sips), static_cast<unsigned>(st.connects),
                  static_cast<unsigned>(st.link_losses), static_cast<unsigned>(psos_->link().rx_stats().rejected()));
  } else {
    const auto& st = can_->stats();
    std::snprintf(buf, sizeof buf, "can %s: tx failures %u port errors %u", can_->link_up() ? "up" : "down",
                  static_cast<unsigned>(st.tx_failures), static_cast<unsigned>(st.port_errors));
  }
  return buf;
}

posix::result<void, policy_error> save_policy(const std::string& path, const controller_type& c,
                                              std::uint32_t generation) {
  std::vector<std::uint8_t> bytes(core::image_size<controller_type::encoder_type>());
  const auto n = core::save_image(c, generation, bytes.data(), bytes.size());
  if (!n.ok()) return policy_error{path + ": cannot build the policy image (" + to_string(n.error()) + ")", n.error()};
  // Crash-safe on an onboard computer that loses power: temporary file,
  // fsync, rename, directory fsync (posix/files.hpp).
  const auto w = posix::write_file_atomic(path, bytes.data(), n.value());
  if (!w) return policy_error{w.error().message, core::status::io_error};
  return {};
}

posix::result<void, policy_error> load_policy(const std::string& path, controller_type& c) {
  // Only a regular file is read (a FIFO without a writer would hang before
  // any signal handler can help). Room for the largest image this
  // controller reads (format version 2), plus one byte to tell a longer
  // file.
  constexpr std::size_t most = core::image_size_max<controller_type::encoder_type>();
  const auto r = posix::read_file(path, most + 1);
  if (!r) {
    const std::string& why = r.error().message;
    switch (r.error().fault) {
      case posix::file_fault::not_found:
        return policy_error{why, core::status::not_found};
      case posix::file_fault::not_regular:
        return policy_error{why + " (a policy image must be a file, not a FIFO, device or directory)",
                            core::status::invalid_argument};
      case posix::file_fault::too_large:
        return policy_error{why, core::status::corrupt};
      default:
        return policy_error{why, core::status::io_error};
    }
  }
  const std::vector<std::uint8_t>& bytes = r.value();
  const core::status s = core::load_image(c, bytes.data(), bytes.size());
  if (s != core::status::ok) {
    const char* why = s == core::status::truncated ? "truncated"
                      : s == core::status::mismatch ? "made for another controller (format, encoder or state count)"
                                              : "corrupt, or a configuration no controller accepts";
    return policy_error{path + ": not a policy image for the 65-state controller (" + to_string(s) + ": " + why + ")",
                        s};
  }
  return {};
}

}  // namespace rprime::linux_target
