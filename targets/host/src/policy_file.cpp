#include "rprime/host/policy_file.hpp"

#include <vector>

namespace rprime::host {
namespace {

std::uint32_t le32(const std::vector<std::uint8_t>& b, std::size_t off) {
  return static_cast<std::uint32_t>(b[off]) | static_cast<std::uint32_t>(b[off + 1]) << 8 |
         static_cast<std::uint32_t>(b[off + 2]) << 16 | static_cast<std::uint32_t>(b[off + 3]) << 24;
}
std::uint16_t le16(const std::vector<std::uint8_t>& b, std::size_t off) {
  return static_cast<std::uint16_t>(b[off] | b[off + 1] << 8);
}

// The encoder an image's bytes claim (the paper's when unreadable or unknown).
experiment::encoder_kind claimed_encoder(const std::vector<std::uint8_t>& b) {
  experiment::encoder_kind e = experiment::encoder_kind::three;
  if (b.size() > 16) (void)experiment::encoder_of_id(b[16], e);
  return e;
}

// Why a file the core refused for encoder `want` is bad, as specifically as the bytes allow.
std::string explain(const std::string& path, const std::vector<std::uint8_t>& b, core::status s, experiment::encoder_kind want) {
  const std::string where = "'" + path + "': ";
  const bool has_magic = b.size() >= 4 && le32(b, 0) == core::image_magic;
  const auto want_id = static_cast<unsigned>(want);
  const unsigned want_states = experiment::state_count_of(want);
  switch (s) {
    case core::status::truncated:
      if (!has_magic) return where + "not an rprime policy image (too short, no RPPI header)";
      return where + "truncated policy image (" + std::to_string(b.size()) + " bytes; its header says " +
             (b.size() >= 12 ? std::to_string(le32(b, 8)) : std::string("more")) + ")";
    case core::status::corrupt: {
      if (!has_magic) return where + "not an rprime policy image (bad magic; expected \"RPPI\")";
      // Intact bytes with values no controller accepts: name the field.
      const auto f = core::detail::read_image_fields(b.data(), b.size(), static_cast<std::uint8_t>(want_id), want_states);
      if (f.ok()) {
        const char* why = core::describe_invalid(f.value().config);
        if (why == nullptr) why = core::describe_invalid(f.value().bands);
        if (why != nullptr) return where + "invalid policy image: its configuration is impossible (" + why + ")";
      }
      return where + "corrupt policy image (CRC-32 mismatch or impossible values): the file is damaged";
    }
    case core::status::mismatch: {
      std::string what = "policy image made for another controller";
      if (b.size() >= 21) {
        const auto version = le16(b, 4);
        if (version < 1 || version > core::image_version) {
          what += ": format version " + std::to_string(version) + " (this rprime reads 1 to " +
                  std::to_string(core::image_version) + ")";
        } else if (b[16] != want_id || le16(b, 18) != want_states) {
          what += ": encoder id " + std::to_string(b[16]) + " with " + std::to_string(le16(b, 18)) +
                  " states (this controller uses encoder " + std::to_string(want_id) + " with " +
                  std::to_string(want_states) + " states)";
        } else {
          what += ": action count or number format differs";
        }
      }
      return where + what;
    }
    default: break;
  }
  return where + "cannot load policy image (" + to_string(s) + ")";
}

// Reads `path` into `bytes` and inspects it as an image of encoder `want`
// (or, with want_claimed, of the encoder the bytes claim; `used` says which).
posix::result<core::image_info> read_and_inspect(const std::string& path, std::vector<std::uint8_t>& bytes,
                                                 experiment::encoder_kind want, bool want_claimed, experiment::encoder_kind& used) {
  auto f = posix::read_file(path, 1u << 20);
  if (!f) return posix::error{f.error().message};
  bytes = std::move(f).value();
  used = want_claimed ? claimed_encoder(bytes) : want;
  const auto r = core::detail::inspect_image(bytes.data(), bytes.size(), static_cast<std::uint8_t>(used),
                                             experiment::state_count_of(used));
  if (!r.ok()) return posix::error{explain(path, bytes, r.error(), used)};
  return r.value();
}

}  // namespace

posix::result<void> save_policy(const std::string& path, const experiment::runtime_controller& c, std::uint32_t generation) {
  std::vector<std::uint8_t> bytes(c.image_bytes());
  const auto n = core::detail::save_image(c, c.bands(), c.encoder_id(), generation, bytes.data(), bytes.size());
  if (!n.ok()) return posix::error{"'" + path + "': cannot build the policy image (" + to_string(n.error()) + ")"};
  bytes.resize(n.value());
  return posix::write_file_atomic(path, bytes);
}

posix::result<core::image_info> inspect_policy(const std::string& path) {
  std::vector<std::uint8_t> bytes;
  experiment::encoder_kind used = experiment::encoder_kind::three;
  return read_and_inspect(path, bytes, experiment::encoder_kind::three, true, used);
}

posix::result<void> load_policy(const std::string& path, experiment::runtime_controller& c, core::image_info* info) {
  std::vector<std::uint8_t> bytes;
  experiment::encoder_kind used = c.encoder();
  const auto f = read_and_inspect(path, bytes, c.encoder(), false, used);
  if (!f) return posix::error{f.error().message};
  const core::status s = core::detail::load_image(c, bytes.data(), bytes.size(), c.encoder_id());
  if (s != core::status::ok) return posix::error{explain(path, bytes, s, c.encoder())};
  if (info != nullptr) *info = f.value();
  return {};
}

posix::result<std::unique_ptr<experiment::runtime_controller>> load_policy_as_saved(const std::string& path, core::image_info& info) {
  const auto inspected = inspect_policy(path);
  if (!inspected) return inspected.error();
  info = inspected.value();
  experiment::encoder_kind e = experiment::encoder_kind::three;
  (void)experiment::encoder_of_id(info.encoder_id, e);  // inspect_policy accepted the id
  auto c = std::make_unique<experiment::runtime_controller>(e);
  if (c->configure(info.config) != core::status::ok) {
    return posix::error{"'" + path + "': the image's configuration is invalid (" + core::describe_invalid(info.config) +
                        ")"};
  }
  if (c->configure_bands(info.bands) != core::status::ok) {
    return posix::error{"'" + path + "': the image's bands are invalid (" + core::describe_invalid(info.bands) + ")"};
  }
  if (const auto f = load_policy(path, *c, nullptr); !f) return f.error();
  return c;
}

}  // namespace rprime::host
