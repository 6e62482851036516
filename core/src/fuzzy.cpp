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
      const membership w = classify_reading(m);  // the winner, 1/2 + |m - boundary| / 2w
      const q16 other = q16::from_raw(q16::one_raw - w.degree.raw);
      const bool lower = w.set == set_at(i);
      out.degree[i] = lower ? w.degree : other;
      out.degree[i + 1] = lower ? other : w.degree;
      return out;
    }
  }
  out.degree[3] = q16::one();
  return out;
}

}  // namespace rprime::core
