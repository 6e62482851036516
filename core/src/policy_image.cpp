#include "rprime/core/policy_image.hpp"

#include "agent_math.hpp"
#include "rprime/core/crc32.hpp"

namespace rprime::core {

namespace {
constexpr std::uint8_t value_frac_bits = 16;
constexpr std::uint8_t rho_frac_bits = 32;

// Little-endian fields, in order, into a flat buffer or, in chunks of
// image_chunk_bytes, to an image_sink; keeps the CRC of what it wrote.
class writer {
 public:
  explicit writer(std::uint8_t* p) : p_(p) {}
  writer(image_sink sink, void* ctx) : sink_(sink), ctx_(ctx) {}
  void u8(std::uint8_t v) {
    crc_ = crc32_update(crc_, &v, 1);
    if (p_ != nullptr) {
      *p_++ = v;
      return;
    }
    chunk_[used_++] = v;
    if (used_ == sizeof chunk_) flush();
  }
  void u16(std::uint16_t v) {
    u8(static_cast<std::uint8_t>(v));
    u8(static_cast<std::uint8_t>(v >> 8));
  }
  void u32(std::uint32_t v) {
    u16(static_cast<std::uint16_t>(v));
    u16(static_cast<std::uint16_t>(v >> 16));
  }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void i64(std::int64_t v) {
    const auto u = static_cast<std::uint64_t>(v);
    u32(static_cast<std::uint32_t>(u));
    u32(static_cast<std::uint32_t>(u >> 32));
  }
  // The CRC-32 of every byte written so far.
  [[nodiscard]] std::uint32_t crc() const { return crc32_final(crc_); }
  // Hands the buffered bytes to the sink (sink mode); after a sink error
  // nothing more is handed on.
  void flush() {
    if (p_ == nullptr && used_ > 0 && error_ == status::ok) error_ = sink_(ctx_, offset_, chunk_, used_);
    offset_ += used_;
    used_ = 0;
  }
  // ok, or the first error the sink returned.
  [[nodiscard]] status error() const { return error_; }

 private:
  std::uint8_t* p_ = nullptr;
  image_sink sink_ = nullptr;
  void* ctx_ = nullptr;
  std::uint8_t chunk_[image_chunk_bytes]{};
  std::size_t used_ = 0;
  std::size_t offset_ = 0;
  status error_ = status::ok;
  std::uint32_t crc_ = crc32_init;
};

class reader {
 public:
  explicit reader(const std::uint8_t* p) : p_(p) {}
  std::uint8_t u8() { return *p_++; }
  std::uint16_t u16() {
    const std::uint16_t lo = u8();
    return static_cast<std::uint16_t>(lo | (std::uint16_t{u8()} << 8));
  }
  std::uint32_t u32() {
    const std::uint32_t lo = u16();
    return lo | (std::uint32_t{u16()} << 16);
  }
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  std::int64_t i64() {
    const std::uint64_t lo = u32();
    return static_cast<std::int64_t>(lo | (std::uint64_t{u32()} << 32));
  }

 private:
  const std::uint8_t* p_;
};

constexpr std::size_t size_for(std::uint16_t states, std::size_t header) {
  return header + std::size_t{states} * action_count * 4 + 4;
}
constexpr std::size_t header_for(std::uint16_t version) {
  return version == 1 ? image_header_size : image_header_size_v2;
}

std::uint32_t read_u32_at(const std::uint8_t* p) {
  reader r(p);
  return r.u32();
}
}  // namespace

namespace detail {
struct image_access {
  static void apply(agent& a, const std::uint8_t* table_bytes, acc32 rho) {
    reader r(table_bytes);
    for (std::size_t i = 0; i < a.table_entries(); ++i) a.table_[i] = q16::from_raw(r.i32());
    a.set_rho(rho);
    a.rho_loaded_ = true;
    a.reset_episode();
  }
};
}  // namespace detail

std::uint16_t image_version_for(const agent_config& c) {
  const agent_config d{};
  const algorithm_info* info = find_algorithm(c.algo);
  const bool paper = info != nullptr && info->paper &&
                     c.phi_power == d.phi_power && c.rho_init == d.rho_init && c.beta_anneal == d.beta_anneal &&
                     c.diffq.eta == d.diffq.eta && c.interpolate == d.interpolate && c.prune == d.prune;
  return paper ? std::uint16_t{1} : std::uint16_t{2};
}

std::size_t image_size_for(const agent_config& c, std::uint16_t state_count) {
  return size_for(state_count, header_for(image_version_for(c)));
}

namespace {
// The image of `a` through `w`: header, table, CRC (total bytes in all).
void write_image(writer& w, const agent& a, const band_config& bands, std::uint8_t encoder_id,
                 std::uint32_t generation, std::uint16_t version, std::size_t header, std::size_t total) {
  const agent_config& c = a.config();
  w.u32(image_magic);
  w.u16(version);
  w.u16(static_cast<std::uint16_t>(header));
  w.u32(static_cast<std::uint32_t>(total));
  w.u32(generation);
  w.u8(encoder_id);
  w.u8(value_frac_bits);
  w.u16(a.state_count());
  w.u8(action_count);
  w.u8(static_cast<std::uint8_t>(c.algo));
  w.u8(static_cast<std::uint8_t>(c.phi));
  w.u8(rho_frac_bits);
  w.i32(c.alpha.raw);
  w.i32(c.r.beta.raw);
  w.i32(c.epsilon.raw);
  w.i32(c.q.gamma.raw);
  w.u32(c.seed);
  w.i32(c.rewards.forward.raw);
  w.i32(c.rewards.spin_right.raw);
  w.i32(c.rewards.spin_left.raw);
  w.i32(c.rewards.backward.raw);
  w.i32(c.rewards.bump.raw);
  for (const std::uint16_t b : bands.boundary_mm) w.u16(b);
  for (const std::uint16_t h : bands.half_width_mm) w.u16(h);
  w.u32(a.counters().updates);
  w.i64(a.rho_raw().raw);
  if (version == 2) {
    w.u8(c.phi_power);
    w.u8(c.interpolate ? 1 : 0);
    w.u8(c.prune);
    w.u8(0);
    w.i32(c.rho_init.raw);
    w.u32(c.beta_anneal);
    w.i32(c.diffq.eta.raw);
  }
  const q16* t = a.table();
  for (std::size_t i = 0; i < a.table_entries(); ++i) w.i32(t[i].raw);
  w.u32(w.crc());
}
}  // namespace

result<std::size_t> detail::save_image(const agent& a, const band_config& bands, std::uint8_t encoder_id,
                                       std::uint32_t generation, std::uint8_t* out, std::size_t capacity) {
  const std::uint16_t version = image_version_for(a.config());
  const std::size_t header = header_for(version);
  const std::size_t total = size_for(a.state_count(), header);
  if (out == nullptr || capacity < total) return status::out_of_range;
  writer w(out);
  write_image(w, a, bands, encoder_id, generation, version, header, total);
  return total;
}

result<std::size_t> detail::save_image_stream(const agent& a, const band_config& bands, std::uint8_t encoder_id,
                                              std::uint32_t generation, image_sink sink, void* ctx) {
  if (sink == nullptr) return status::invalid_argument;
  const std::uint16_t version = image_version_for(a.config());
  const std::size_t header = header_for(version);
  const std::size_t total = size_for(a.state_count(), header);
  writer w(sink, ctx);
  write_image(w, a, bands, encoder_id, generation, version, header, total);
  w.flush();
  if (w.error() != status::ok) return w.error();
  return total;
}

result<image_info> detail::read_image_fields(const std::uint8_t* data, std::size_t len, std::uint8_t encoder_id,
                                             std::uint16_t state_count) {
  if (data == nullptr || len < image_prefix_size) return status::truncated;
  reader r(data);
  if (r.u32() != image_magic) return status::corrupt;
  const std::uint16_t version = r.u16();
  const std::uint16_t header = r.u16();
  const std::uint32_t total = r.u32();
  if (total > len) return status::truncated;
  if (total < image_prefix_size + 4) return status::corrupt;
  if (crc32(data, total - 4) != read_u32_at(data + total - 4)) return status::corrupt;
  if ((version != 1 && version != 2) || header != header_for(version)) return status::mismatch;
  if (total < header + 4u) return status::corrupt;

  image_info info{};
  info.version = version;
  info.size = total;
  info.generation = r.u32();
  info.encoder_id = r.u8();
  const std::uint8_t frac = r.u8();
  info.state_count = r.u16();
  const std::uint8_t actions = r.u8();
  const std::uint8_t algo = r.u8();
  const std::uint8_t phi = r.u8();
  const std::uint8_t rfrac = r.u8();
  if (info.encoder_id != encoder_id || info.state_count != state_count || actions != action_count ||
      frac != value_frac_bits || rfrac != rho_frac_bits) {
    return status::mismatch;
  }
  if (total != size_for(info.state_count, header)) return status::corrupt;
  info.config.algo = static_cast<algorithm>(algo);
  info.config.phi = static_cast<phi_source>(phi);
  info.config.alpha = q30::from_raw(r.i32());
  info.config.r.beta = q30::from_raw(r.i32());
  info.config.epsilon = q30::from_raw(r.i32());
  info.config.q.gamma = q30::from_raw(r.i32());
  info.config.seed = r.u32();
  info.config.rewards.forward = q16::from_raw(r.i32());
  info.config.rewards.spin_right = q16::from_raw(r.i32());
  info.config.rewards.spin_left = q16::from_raw(r.i32());
  info.config.rewards.backward = q16::from_raw(r.i32());
  info.config.rewards.bump = q16::from_raw(r.i32());
  for (std::uint16_t& b : info.bands.boundary_mm) b = r.u16();
  for (std::uint16_t& h : info.bands.half_width_mm) h = r.u16();
  info.updates = r.u32();
  info.rho = acc32{r.i64()};
  // The range the step keeps ρ in: beyond it ρ's q16 rounding would wrap.
  if (info.rho.raw > detail::rho_max_raw || info.rho.raw < detail::rho_min_raw) return status::corrupt;
  if (version == 2) {
    info.config.phi_power = r.u8();
    const std::uint8_t interpolate = r.u8();
    if (interpolate > 1) return status::corrupt;
    info.config.interpolate = interpolate == 1;
    info.config.prune = r.u8();
    (void)r.u8();
    info.config.rho_init = q16::from_raw(r.i32());
    info.config.beta_anneal = r.u32();
    info.config.diffq.eta = q30::from_raw(r.i32());
  }
  return info;
}

result<image_info> detail::inspect_image(const std::uint8_t* data, std::size_t len, std::uint8_t encoder_id,
                                         std::uint16_t state_count) {
  const result<image_info> info = read_image_fields(data, len, encoder_id, state_count);
  if (!info.ok()) return info;
  // One validation for every reader (host, rprime-linux, firmware): an image
  // no controller could be configured with is not a policy.
  if (validate(info.value().config) != status::ok || validate(info.value().bands) != status::ok) {
    return status::corrupt;
  }
  return info;
}

status detail::load_image(agent& a, const std::uint8_t* data, std::size_t len, std::uint8_t encoder_id) {
  const result<image_info> info = inspect_image(data, len, encoder_id, a.state_count());
  if (!info.ok()) return info.error();
  image_access::apply(a, data + header_for(info.value().version), info.value().rho);
  return status::ok;
}

}  // namespace rprime::core
