#include "rprime/can/messages.hpp"

namespace rprime::can {
namespace detail {
void signal_not_in_the_message_table();  // never defined: calling it in consteval is a compile error
}  // namespace detail

namespace {

constexpr std::size_t max_signals = 8;

// Index of `name` in message `can_id`; a compile error if it is not there.
consteval std::uint8_t sig(std::uint16_t can_id, const char* name) {
  const int k = message_index(can_id);
  const int i = k < 0 ? -1 : find_signal(messages[k], name);
  if (i < 0) detail::signal_not_in_the_message_table();
  return static_cast<std::uint8_t>(i);
}

const message_def& def(std::uint16_t can_id) { return *find_message(can_id); }  // pre: in the set

constexpr std::uint64_t used_bits(const message_def& m) {
  std::uint64_t used = 0;
  for (std::size_t i = 0; i < m.signal_count; ++i) {
    const signal_def& s = m.signals[i];
    used |= ((std::uint64_t{1} << s.length) - 1) << s.start_bit;
  }
  return used;
}

std::uint64_t payload(const hal::can_frame& f) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < 8; ++i) v |= std::uint64_t{f.data[i]} << (8 * i);
  return v;
}

// true when s carries no value: its gate bit (signal_def::gate) is 0.
// pre: raws holds the message's raw values.
bool gated_off(const signal_def& s, const std::int32_t* raws) { return s.gate >= 0 && raws[s.gate] == 0; }

// Packs raws[i] into signal i of m. Returns invalid_argument when one is
// outside its range.
core::result<hal::can_frame> pack(const message_def& m, const std::int32_t* raws) {
  hal::can_frame f{};
  f.id = m.id;
  f.dlc = m.dlc;
  for (std::size_t i = 0; i < m.signal_count; ++i) {
    const signal_def& s = m.signals[i];
    if (!gated_off(s, raws) && (raws[i] < s.raw_min || raws[i] > s.raw_max)) return core::status::invalid_argument;
    set_raw(f, s, raws[i]);
  }
  return f;
}

// Unpacks every signal of m from f into raws. Returns: ok; truncated for the
// wrong DLC; out_of_range for a signal outside its range or a set bit that
// belongs to no signal.
core::status unpack(const hal::can_frame& f, const message_def& m, std::int32_t* raws) {
  if (f.dlc != m.dlc) return core::status::truncated;
  const std::uint64_t live = m.dlc == 8 ? ~std::uint64_t{0} : (std::uint64_t{1} << (8 * m.dlc)) - 1;
  if ((payload(f) & live & ~used_bits(m)) != 0) return core::status::out_of_range;
  for (std::size_t i = 0; i < m.signal_count; ++i) {
    const signal_def& s = m.signals[i];
    raws[i] = get_raw(f, s);
  }
  for (std::size_t i = 0; i < m.signal_count; ++i) {
    const signal_def& s = m.signals[i];
    if (!gated_off(s, raws) && (raws[i] < s.raw_min || raws[i] > s.raw_max)) return core::status::out_of_range;
  }
  return core::status::ok;
}

constexpr std::uint16_t sonar_ids[sonar_frame_count] = {id::sonar_a, id::sonar_b, id::sonar_c};

core::result<hal::can_frame> encode_status(std::uint16_t can_id, const status_msg& m) {
  std::int32_t r[max_signals]{};
  r[sig(id::robot_status, "seq")] = m.seq;
  r[sig(id::robot_status, "state")] = m.state;
  r[sig(id::robot_status, "rx_errors")] = m.rx_errors;
  r[sig(id::robot_status, "bus_errors")] = m.bus_errors;
  r[sig(id::robot_status, "watchdog_stops")] = m.events;
  return pack(def(can_id), r);
}

// Both status messages share one layout (checked below), so robot_status's
// indices serve both.
static_assert(sig(id::robot_status, "seq") == sig(id::controller_status, "seq") &&
              sig(id::robot_status, "state") == sig(id::controller_status, "state") &&
              sig(id::robot_status, "rx_errors") == sig(id::controller_status, "rx_errors") &&
              sig(id::robot_status, "bus_errors") == sig(id::controller_status, "bus_errors") &&
              sig(id::robot_status, "watchdog_stops") == sig(id::controller_status, "link_losses"));

status_msg decode_status(const std::int32_t* r) {
  status_msg m;
  m.seq = static_cast<std::uint8_t>(r[sig(id::robot_status, "seq")]);
  m.state = static_cast<std::uint8_t>(r[sig(id::robot_status, "state")]);
  m.rx_errors = static_cast<std::uint16_t>(r[sig(id::robot_status, "rx_errors")]);
  m.bus_errors = static_cast<std::uint16_t>(r[sig(id::robot_status, "bus_errors")]);
  m.events = static_cast<std::uint16_t>(r[sig(id::robot_status, "watchdog_stops")]);
  return m;
}

}  // namespace

std::int32_t get_raw(const hal::can_frame& f, const signal_def& s) {
  const std::uint64_t mask = (std::uint64_t{1} << s.length) - 1;
  const std::uint64_t u = (payload(f) >> s.start_bit) & mask;
  if (s.is_signed && ((u >> (s.length - 1)) & 1u) != 0) {
    return static_cast<std::int32_t>(static_cast<std::int64_t>(u) - (std::int64_t{1} << s.length));
  }
  return static_cast<std::int32_t>(u);
}

void set_raw(hal::can_frame& f, const signal_def& s, std::int32_t raw) {
  const std::uint64_t mask = (std::uint64_t{1} << s.length) - 1;
  const std::uint64_t u = static_cast<std::uint64_t>(static_cast<std::int64_t>(raw)) & mask;
  std::uint64_t v = payload(f);
  v = (v & ~(mask << s.start_bit)) | (u << s.start_bit);
  for (std::size_t i = 0; i < 8; ++i) f.data[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

core::result<hal::can_frame> encode(const stop_msg& m) {
  std::int32_t r[max_signals]{};
  r[sig(id::stop, "reason")] = static_cast<std::int32_t>(m.reason);
  return pack(def(id::stop), r);
}

core::result<hal::can_frame> encode(const motor_cmd_msg& m) {
  // Action mode needs an action; velocity mode must not carry one.
  if (m.mode == motor_mode::action ? m.action >= core::action_count : m.action != no_action) {
    return core::status::invalid_argument;
  }
  std::int32_t r[max_signals]{};
  r[sig(id::motor_cmd, "mode")] = static_cast<std::int32_t>(m.mode);
  r[sig(id::motor_cmd, "action")] = m.action;
  r[sig(id::motor_cmd, "v")] = m.v_mm_s;
  r[sig(id::motor_cmd, "omega")] = m.omega_cdeg_s;
  r[sig(id::motor_cmd, "cycle")] = m.cycle;
  return pack(def(id::motor_cmd), r);
}

core::result<hal::can_frame> encode(const sonar_msg& m) {
  if (m.part >= sonar_frame_count) return core::status::invalid_argument;
  const std::uint16_t can_id = sonar_ids[m.part];
  const message_def& d = def(can_id);
  if ((m.valid_bits >> m.count()) != 0) return core::status::invalid_argument;
  std::int32_t r[max_signals]{};
  // Layout (all three frames): cycle, valid bits..., ranges... (message_set.hpp).
  std::size_t k = 0;
  r[k++] = m.cycle;
  for (std::uint8_t i = 0; i < m.count(); ++i) r[k++] = (m.valid_bits >> i) & 1;
  for (std::uint8_t i = 0; i < m.count(); ++i) r[k++] = m.range_mm[i];
  if (k != d.signal_count) return core::status::invalid_argument;
  return pack(d, r);
}

static_assert(sig(id::sonar_a, "cycle") == 0 && sig(id::sonar_a, "valid0") == 1 &&
              sig(id::sonar_a, "range0") == 4 && sig(id::sonar_a, "range2") == 6 &&
              sig(id::sonar_b, "valid3") == 1 && sig(id::sonar_b, "range3") == 4 &&
              sig(id::sonar_c, "valid6") == 1 && sig(id::sonar_c, "range6") == 2,
              "encode(sonar_msg) relies on the sonar frames' signal order");

core::result<hal::can_frame> encode(const bump_msg& m) {
  std::int32_t r[max_signals]{};
  r[sig(id::bump, "cycle")] = m.cycle;
  r[sig(id::bump, "bump_left")] = m.bump_left ? 1 : 0;
  r[sig(id::bump, "bump_right")] = m.bump_right ? 1 : 0;
  r[sig(id::bump, "stall_left")] = m.stall_left ? 1 : 0;
  r[sig(id::bump, "stall_right")] = m.stall_right ? 1 : 0;
  return pack(def(id::bump), r);
}

core::result<hal::can_frame> encode_robot_status(const status_msg& m) { return encode_status(id::robot_status, m); }
core::result<hal::can_frame> encode_controller_status(const status_msg& m) {
  return encode_status(id::controller_status, m);
}

motor_cmd_msg velocity_command(std::int16_t v_mm_s, std::int16_t omega_deg_s, std::uint8_t cycle) {
  motor_cmd_msg m;
  m.mode = motor_mode::velocity;
  m.action = no_action;
  m.v_mm_s = v_mm_s;
  // 0.01 deg/s in an int16 covers +/-327 deg/s: saturate beyond.
  const std::int32_t c = std::int32_t{omega_deg_s} * 100;
  m.omega_cdeg_s = static_cast<std::int16_t>(c > 32767 ? 32767 : (c < -32768 ? -32768 : c));
  m.cycle = cycle;
  return m;
}

motor_cmd_msg action_command(core::action a, std::uint8_t cycle) {
  motor_cmd_msg m;
  m.mode = motor_mode::action;
  m.action = static_cast<std::uint8_t>(a);
  m.cycle = cycle;
  return m;
}

core::result<message> decode(const hal::can_frame& f) {
  if (f.error) return core::status::bus_error;
  if (f.extended) return core::status::not_found;
  const message_def* d = find_message(f.id);
  if (d == nullptr) return core::status::not_found;
  std::int32_t r[max_signals]{};
  const core::status st = unpack(f, *d, r);
  if (st != core::status::ok) return st;

  message out;
  switch (d->id) {
    case id::stop:
      out.k = kind::stop;
      out.stop.reason = static_cast<stop_reason>(r[sig(id::stop, "reason")]);
      break;
    case id::motor_cmd: {
      out.k = kind::motor_cmd;
      motor_cmd_msg& m = out.motor;
      m.mode = static_cast<motor_mode>(r[sig(id::motor_cmd, "mode")]);
      m.action = static_cast<std::uint8_t>(r[sig(id::motor_cmd, "action")]);
      m.v_mm_s = static_cast<std::int16_t>(r[sig(id::motor_cmd, "v")]);
      m.omega_cdeg_s = static_cast<std::int16_t>(r[sig(id::motor_cmd, "omega")]);
      m.cycle = static_cast<std::uint8_t>(r[sig(id::motor_cmd, "cycle")]);
      if (m.mode == motor_mode::action ? m.action >= core::action_count : m.action != no_action) {
        return core::status::out_of_range;
      }
      break;
    }
    case id::sonar_a:
    case id::sonar_b:
    case id::sonar_c: {
      out.k = kind::sonar;
      sonar_msg& m = out.sonar;
      m.part = static_cast<std::uint8_t>(d->id - id::sonar_a);
      m.cycle = static_cast<std::uint8_t>(r[0]);
      const std::uint8_t n = m.count();
      for (std::uint8_t i = 0; i < n; ++i) {
        m.valid_bits = static_cast<std::uint8_t>(m.valid_bits | (r[1 + i] << i));
        m.range_mm[i] = static_cast<std::uint16_t>(r[1 + n + i]);
      }
      break;
    }
    case id::bump:
      out.k = kind::bump;
      out.bump.cycle = static_cast<std::uint8_t>(r[sig(id::bump, "cycle")]);
      out.bump.bump_left = r[sig(id::bump, "bump_left")] != 0;
      out.bump.bump_right = r[sig(id::bump, "bump_right")] != 0;
      out.bump.stall_left = r[sig(id::bump, "stall_left")] != 0;
      out.bump.stall_right = r[sig(id::bump, "stall_right")] != 0;
      break;
    case id::robot_status:
      out.k = kind::robot_status;
      out.status = decode_status(r);
      break;
    case id::controller_status:
      out.k = kind::controller_status;
      out.status = decode_status(r);
      break;
    default:
      return core::status::not_found;
  }
  return out;
}

void rx_counters::count_error(core::status s, const hal::can_frame& f) {
  auto bump = [](std::uint32_t& c) {
    if (c != 0xFFFFFFFFu) ++c;
  };
  switch (s) {
    case core::status::bus_error:
      bump(error_frames);
      if ((f.id & error_class::bus_off) != 0) bump(bus_off);
      break;
    case core::status::not_found: bump(unknown_id); break;
    case core::status::truncated: bump(wrong_dlc); break;
    default: bump(bad_value); break;
  }
}

}  // namespace rprime::can
