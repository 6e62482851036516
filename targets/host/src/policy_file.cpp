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

// Why a file the core refused is bad, as specifically as the bytes allow.
std::string explain(const std::string& path, const std::vector<std::uint8_t>& b, status s) {
  const std::string where = "'" + path + "': ";
  constexpr std::size_t expected = core::image_size<controller::encoder_type>();
  const bool has_magic = b.size() >= 4 && le32(b, 0) == core::image_magic;
  switch (s) {
    case status::truncated:
      if (!has_magic) return where + "not an rprime policy image (too short, no RPPI header)";
      return where + "truncated policy image (" + std::to_string(b.size()) + " bytes; its header says " +
             (b.size() >= 12 ? std::to_string(le32(b, 8)) : std::string("more")) + ")";
    case status::corrupt:
      if (!has_magic) return where + "not an rprime policy image (bad magic; expected \"RPPI\")";
      return where + "corrupt policy image (CRC-32 mismatch or impossible values): the file is damaged";
    case status::mismatch: {
      std::string what = "policy image made for another controller";
      if (b.size() >= 21) {
        const auto version = le16(b, 4);
        if (version != core::image_version) {
          what += ": format version " + std::to_string(version) + " (this rprime reads " +
                  std::to_string(core::image_version) + ")";
        } else if (b[16] != controller::encoder_type::id || le16(b, 18) != controller::state_count) {
          what += ": encoder id " + std::to_string(b[16]) + " with " + std::to_string(le16(b, 18)) +
                  " states (this rprime uses encoder " + std::to_string(controller::encoder_type::id) + " with " +
                  std::to_string(controller::state_count) + " states)";
        } else {
          what += ": action count or number format differs";
        }
      }
      return where + what;
    }
    default: break;
  }
  return where + "cannot load policy image (" + to_string(s) + "; expected " + std::to_string(expected) + " bytes)";
}

file_status read_and_inspect(const std::string& path, std::vector<std::uint8_t>& bytes, core::image_info& info) {
  file_status f = read_file(path, bytes, 1u << 20);
  if (!f.ok) return f;
  const auto r = core::inspect_image<controller::encoder_type>(bytes.data(), bytes.size());
  if (!r.ok()) return file_status::failure(explain(path, bytes, r.error()));
  info = r.value();
  return file_status::success();
}

}  // namespace

file_status save_policy(const std::string& path, const controller& c, std::uint32_t generation) {
  std::vector<std::uint8_t> bytes(core::image_size<controller::encoder_type>());
  const auto n = core::save_image(c, generation, bytes.data(), bytes.size());
  if (!n.ok()) return file_status::failure("'" + path + "': cannot build the policy image (" + to_string(n.error()) + ")");
  bytes.resize(n.value());
  return write_file_atomic(path, bytes);
}

file_status inspect_policy(const std::string& path, core::image_info& info) {
  std::vector<std::uint8_t> bytes;
  return read_and_inspect(path, bytes, info);
}

file_status load_policy(const std::string& path, controller& c, core::image_info* info) {
  std::vector<std::uint8_t> bytes;
  core::image_info tmp;
  file_status f = read_and_inspect(path, bytes, tmp);
  if (!f.ok) return f;
  const status s = core::load_image(c, bytes.data(), bytes.size());
  if (s != status::ok) return file_status::failure(explain(path, bytes, s));
  if (info != nullptr) *info = tmp;
  return file_status::success();
}

}  // namespace rprime::host
