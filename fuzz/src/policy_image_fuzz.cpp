// Fuzz target: the policy-image loader (core/policy_image) and the host's
// policy files (targets/host policy_file: read, validate, explain). The
// first input byte is a mode, the rest is the image:
//   bit 0: repair the total-size field and the CRC-32 first, so mutations
//          reach the checks behind the CRC (version, encoder, sizes, ρ);
//   bit 1: also load it as a file through host::load_policy.
// Checks beyond "no crash": inspect and load agree; a failed load leaves
// the controller untouched; a loaded image saves back with the same table
// and ρ bytes; the controller then runs learn/eval steps on the loaded
// values (UBSan: no overflow on extreme tables or ρ), and a host refusal
// names the file.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "fuzz_util.hpp"
#include "rprime/core/crc32.hpp"
#include "rprime/core/policy_image.hpp"
#include "rprime/host/policy_file.hpp"
#include "rprime/posix/process.hpp"

namespace {

using namespace rprime;
using rprime::fuzz::check;
using ctrl_t = core::paper_controller;
constexpr std::size_t table_bytes = std::size_t{ctrl_t::state_count} * core::action_count * 4;

std::uint16_t le16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }

void put_le32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

// A deterministic walk through sonar ranges for the steps after a load.
core::observation observation_at(std::uint32_t k) {
  core::observation o;
  std::uint32_t x = k * 2654435761u + 12345u;
  for (std::uint8_t d = 0; d < core::sonar_count; ++d) {
    x = x * 1664525u + 1013904223u;
    o.range_mm[d] = static_cast<std::uint16_t>(100 + (x >> 16) % 5200);
  }
  o.valid_mask = static_cast<std::uint8_t>((x >> 8) & 0x7F);
  o.bump = (x & 0x1F) == 0;
  return o;
}

std::string temp_path() {
  const char* dir = std::getenv("TMPDIR");
  std::string base = dir != nullptr && *dir != '\0' ? dir : "/tmp";
  return base + "/rprime-policy-fuzz-" + std::to_string(posix::process_id()) + ".rpt";
}

}  // namespace

// NOLINTNEXTLINE(readability-identifier-naming): the entry point libFuzzer calls
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t mode = data[0];
  std::vector<std::uint8_t> img(data + 1, data + size);
  if ((mode & 1) != 0 && img.size() >= 16) {
    put_le32(img.data() + 8, static_cast<std::uint32_t>(img.size()));
    put_le32(img.data() + img.size() - 4, core::crc32(img.data(), img.size() - 4));
  }

  static ctrl_t c;  // 1.5 KB; reset per input
  c.reset();
  const std::uint32_t crc_before = c.table_crc();
  const core::result<core::image_info> info = core::inspect_image<ctrl_t::encoder_type>(img.data(), img.size());
  const core::status st = core::load_image(c, img.data(), img.size());
  check(info.ok() == (st == core::status::ok), "inspect_image and load_image disagree");
  if (!info.ok()) {
    check(info.error() == st, "inspect_image and load_image report different errors");
    check(st == core::status::truncated || st == core::status::corrupt || st == core::status::mismatch,
          "load_image returned an undocumented status");
    check(c.table_crc() == crc_before && c.rho_raw().raw == 0, "a failed load changed the controller");
  } else {
    const std::size_t header_in = le16(img.data() + 6);
    check(info.value().size == header_in + table_bytes + 4 && img.size() >= info.value().size,
          "a loaded image has another size than its header implies");
    std::vector<std::uint8_t> out(core::image_size_max<ctrl_t::encoder_type>());
    const core::result<std::size_t> n = core::save_image(c, 0, out.data(), out.size());
    check(n.ok(), "save_image failed after a load");
    const std::size_t header_out = le16(out.data() + 6);
    check(n.value() == header_out + table_bytes + 4, "a saved image has another size than its header implies");
    check(std::memcmp(out.data() + 80, img.data() + 80, 8) == 0, "load then save changed rho");
    check(std::memcmp(out.data() + header_out, img.data() + header_in, table_bytes) == 0,
          "load then save changed the table");
    check(core::inspect_image<ctrl_t::encoder_type>(out.data(), n.value()).ok(), "a saved image does not inspect");
    for (std::uint32_t k = 0; k < 64; ++k) {
      const core::observation o = observation_at(k);
      const core::action a = (k & 1) != 0 ? c.learn_step(o) : c.eval_step(o);
      check(static_cast<std::uint8_t>(a) < core::action_count, "the controller chose an action out of range");
    }
  }

  if ((mode & 2) != 0) {
    static const std::string path = temp_path();
    FILE* f = std::fopen(path.c_str(), "wb");
    check(f != nullptr, "cannot write the temporary policy file");
    check(std::fwrite(img.data(), 1, img.size(), f) == img.size(), "short write of the temporary policy file");
    std::fclose(f);
    auto hc = std::make_unique<experiment::runtime_controller>();
    core::image_info hinfo;
    const auto fs = host::load_policy(path, *hc, &hinfo);
    check(fs.ok() == info.ok(), "host::load_policy and the core disagree");
    if (!fs)
      check(fs.error().message.find(path) != std::string::npos, "a refused policy file's message does not name it");
    (void)std::remove(path.c_str());
  }
  return 0;
}
