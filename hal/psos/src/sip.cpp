#include "rprime/psos/sip.hpp"

namespace rprime::psos {
namespace {

char lower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

bool iequal(const char* a, const char* b) {
  for (; *a != '\0' && *b != '\0'; ++a, ++b) {
    if (lower(*a) != lower(*b)) return false;
  }
  return *a == *b;
}

constexpr std::int64_t e6 = 1000000;

}  // namespace

const robot_profile* find_profile(const char* subclass) {
  if (subclass == nullptr) return nullptr;
  for (const char* p1 : {"pion1m", "pion1x", "psos1x", "psos43m"}) {
    if (iequal(subclass, p1)) return &pioneer1;
  }
  for (const robot_profile& p : profiles) {
    if (iequal(subclass, p.subclass)) return &p;
  }
  return nullptr;
}

core::status decode_sip(const packet_view& p, const robot_profile& prof, sip& out, sip_errors* errors) {
  if (!is_sip_type(p.type)) {
    if (errors != nullptr) ++errors->bad_type;
    return core::status::invalid_argument;
  }
  const auto bad_length = [&](std::size_t expected, core::status why) {
    if (errors != nullptr) {
      ++errors->bad_length;
      errors->last_length = static_cast<std::uint8_t>(p.size);
      errors->last_expected = static_cast<std::uint8_t>(expected > 0xFF ? 0xFF : expected);
    }
    return why;
  };
  if (p.size < 24) return bad_length(24, core::status::truncated);
  const std::uint8_t* d = p.data;
  const std::uint8_t n = d[18];
  const std::size_t core_len = 24u + 3u * n;  // both layouts: up to Digout
  if (p.size < core_len) return bad_length(core_len, core::status::truncated);
  const bool longer = p.size > core_len;
  if (longer && (prof.layouts & layout_p2os) == 0) return bad_length(core_len, core::status::mismatch);
  // Every check before the first write: a rejected SIP leaves `out` as it was.
  for (std::uint8_t i = 0; i < n; ++i) {
    const std::uint8_t disc = d[19 + std::size_t{3} * i];
    if (disc >= prof.sonar_count) {
      if (errors != nullptr) {
        ++errors->bad_disc;
        errors->last_disc = disc;
      }
      return core::status::out_of_range;
    }
  }
  out.layout = (longer || (prof.layouts & layout_psos) == 0) ? layout_p2os : layout_psos;
  out.trailer = static_cast<std::uint8_t>(p.size - core_len);
  out.type = p.type;
  // ARIA masks positions to 15 bits.
  out.x_raw = static_cast<std::uint16_t>(get_u16(d) & 0x7FFF);
  out.y_raw = static_cast<std::uint16_t>(get_u16(d + 2) & 0x7FFF);
  out.x_mm = scale(out.x_raw, prof.dist_conv_e6, e6);
  out.y_mm = scale(out.y_raw, prof.dist_conv_e6, e6);
  out.th_raw = get_s16(d + 4);
  out.th_mrad = scale(out.th_raw, prof.angle_conv_e9, e6);  // rad x1e9 / 1e6 = mrad
  out.left_mm_s = scale(get_s16(d + 6), prof.vel_conv_e6, e6);
  out.right_mm_s = scale(get_s16(d + 8), prof.vel_conv_e6, e6);
  out.battery_dv = d[10];
  out.stall_left = (d[11] & 1) != 0;
  out.stall_right = (d[12] & 1) != 0;
  out.bumpers = static_cast<std::uint16_t>(((d[12] & 0xFE) << 8) | (d[11] & 0xFE));
  out.control = get_s16(d + 13);
  out.ptu = get_u16(d + 15);
  out.say = d[17];
  out.reading_count = n;
  for (std::uint8_t i = 0; i < n; ++i) {
    const std::uint8_t* r = d + 19 + std::size_t{3} * i;
    const std::uint16_t raw = get_u16(r + 1);
    const std::int32_t mm = scale(raw, prof.range_conv_e6, e6);
    out.readings[i] = {r[0], raw, static_cast<std::uint16_t>(mm > 0xFFFF ? 0xFFFF : mm)};
  }
  const std::uint8_t* t = d + 19 + std::size_t{3} * n;
  out.timer = get_u16(t);
  out.analog = t[2];
  out.digin = t[3];
  out.digout = t[4];
  return core::status::ok;
}

core::result<frame> encode_sip(const sip_raw& s) {
  if (s.reading_count > max_sip_readings || s.trailer_len > sizeof s.trailer ||
      24u + 3u * s.reading_count + s.trailer_len > max_data) {
    return core::status::invalid_argument;
  }
  std::uint8_t d[max_data];
  std::size_t k = 0;
  auto u8 = [&](std::uint32_t v) { d[k++] = static_cast<std::uint8_t>(v & 0xFF); };
  auto u16 = [&](std::uint32_t v) {
    u8(v);
    u8(v >> 8);
  };
  auto s16 = [&](std::int16_t v) { u16(static_cast<std::uint16_t>(v)); };
  u16(s.x & 0x7FFFu);
  u16(s.y & 0x7FFFu);
  s16(s.th);
  s16(s.left);
  s16(s.right);
  u8(s.battery_dv);
  u16(s.stall);
  s16(s.control);
  u16(s.ptu);
  u8(s.say);
  u8(s.reading_count);
  for (std::uint8_t i = 0; i < s.reading_count; ++i) {
    u8(s.readings[i].disc);
    u16(s.readings[i].raw);
  }
  u16(s.timer);
  u8(s.analog);
  u8(s.digin);
  u8(s.digout);
  for (std::uint8_t i = 0; i < s.trailer_len; ++i) u8(s.trailer[i]);
  return frame::make(s.type, d, k);
}

}  // namespace rprime::psos
