#include "rprime/core/fuzzy.hpp"

namespace rprime::core {

namespace {
constexpr std::int32_t lo_edge(const band_config& c, int i) {
  return std::int32_t{c.boundary_mm[i]} - std::int32_t{c.half_width_mm[i]};
}
constexpr std::int32_t hi_edge(const band_config& c, int i) {
  return std::int32_t{c.boundary_mm[i]} + std::int32_t{c.half_width_mm[i]};
}
constexpr std::uint16_t clamp_mm(std::uint16_t mm) {
  if (mm < fuzzy_min_mm) return fuzzy_min_mm;
  if (mm > fuzzy_max_mm) return fuzzy_max_mm;
  return mm;
}
constexpr fuzzy_set set_at(int i) { return static_cast<fuzzy_set>(i); }
}  // namespace

const char* describe_invalid(const band_config& c) {
  for (int i = 0; i < 3; ++i) {
    if (c.half_width_mm[i] < 1) return "every band half-width must be at least 1 mm";
  }
  if (!(c.boundary_mm[0] < c.boundary_mm[1] && c.boundary_mm[1] < c.boundary_mm[2])) {
    return "band boundaries must be strictly increasing (nearest|near < near|far < far|farthest)";
  }
  if (lo_edge(c, 0) < fuzzy_min_mm) return "the nearest/near band starts below 200 mm";
  if (hi_edge(c, 2) > fuzzy_max_mm) return "the far/farthest band ends above 5000 mm";
  if (hi_edge(c, 0) > lo_edge(c, 1)) {
    return "the nearest/near and near/far bands overlap: near never reaches degree 1";
  }
  if (hi_edge(c, 1) > lo_edge(c, 2)) {
    return "the near/far and far/farthest bands overlap: far never reaches degree 1";
  }
  return nullptr;
}

status validate(const band_config& c) {
  return describe_invalid(c) == nullptr ? status::ok : status::invalid_argument;
}

result<fuzzy_encoder> fuzzy_encoder::make(const band_config& c) {
  if (validate(c) != status::ok) return status::invalid_argument;
  return fuzzy_encoder(c, 0);
}

status fuzzy_encoder::configure(const band_config& c) {
  if (validate(c) != status::ok) return status::invalid_argument;
  *this = fuzzy_encoder(c, 0);
  return status::ok;
}

q16 fuzzy_encoder::upper_degree(int band, std::uint16_t mm) const {
  const std::int32_t d = std::int32_t{mm} - std::int32_t{config_.boundary_mm[band]};
  const std::uint32_t mag = static_cast<std::uint32_t>(d < 0 ? -d : d);
  const auto r = static_cast<std::int32_t>((std::uint64_t{mag} * slope_[band] + (1u << 15)) >> 16);
  std::int32_t raw = d < 0 ? q16::one_raw / 2 - r : q16::one_raw / 2 + r;
  if (raw < 0) raw = 0;
  if (raw > q16::one_raw) raw = q16::one_raw;
  return q16::from_raw(raw);
}

membership fuzzy_encoder::classify(std::uint16_t mm, bool valid) const {
  if (!valid) return {fuzzy_set::farthest, q16::one()};
  const std::uint16_t m = clamp_mm(mm);
  for (int i = 0; i < 3; ++i) {
    if (m < lo_edge(config_, i)) return {set_at(i), q16::one()};
    if (m <= hi_edge(config_, i)) {
      const q16 up = upper_degree(i, m);
      if (m <= config_.boundary_mm[i]) return {set_at(i), q16::from_raw(q16::one_raw - up.raw)};
      return {set_at(i + 1), up};
    }
  }
  return {fuzzy_set::farthest, q16::one()};
}

set_degrees fuzzy_encoder::degrees(std::uint16_t mm, bool valid) const {
  set_degrees out{};
  if (!valid) {
    out.degree[3] = q16::one();
    return out;
  }
  const std::uint16_t m = clamp_mm(mm);
  for (int i = 0; i < 3; ++i) {
    if (m < lo_edge(config_, i)) {
      out.degree[i] = q16::one();
      return out;
    }
    if (m <= hi_edge(config_, i)) {
      const q16 up = upper_degree(i, m);
      out.degree[i] = q16::from_raw(q16::one_raw - up.raw);
      out.degree[i + 1] = up;
      return out;
    }
  }
  out.degree[3] = q16::one();
  return out;
}

}  // namespace rprime::core
