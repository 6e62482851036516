#include "rprime/host/export_table.hpp"

#include <cstdio>

#include "rprime/core/crc32.hpp"
#include "rprime/core/turn_encoder.hpp"
#include "rprime/host/policy_file.hpp"
#include "rprime/host/preflight.hpp"
#include "rprime/store/policy_store.hpp"

namespace rprime::host {
namespace {

constexpr std::size_t generation_offset = 12;  // policy_image.hpp format v1

void put_le32(std::vector<std::uint8_t>& b, std::size_t off, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[off + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}

}  // namespace

std::size_t firmware_slot_bytes(std::uint16_t state_count) { return store::slot_bytes_for(state_count); }

posix::result<void> build_slot_image(const export_options& o, std::vector<std::uint8_t>& slot,
                                     std::uint32_t& generation) {
  const auto inspected = inspect_policy(o.policy);  // validates magic, CRC, encoder, size
  if (!inspected) return inspected.error();
  const core::image_info& info = inspected.value();
  if (info.encoder_id != core::three_signal_encoder::id && info.encoder_id != core::turn_memory_encoder::id) {
    return posix::error{"'" + o.policy + "': a table of encoder " + std::to_string(info.encoder_id) + " (" +
                        std::to_string(info.state_count) +
                        " states); the firmware runs the paper's 65-state agent (rprime_firmware) and the "
                        "recommended 195-state learner (rprime_firmware_roaming)"};
  }
  auto read = posix::read_file(o.policy, 1u << 20);
  if (!read) return posix::error{read.error().message};
  std::vector<std::uint8_t> image = std::move(read).value();
  image.resize(info.size);
  const std::size_t slot_size = o.slot_size != 0 ? o.slot_size : firmware_slot_bytes(info.state_count);
  if (info.size > slot_size) {
    return posix::error{"'" + o.policy + "': the " + std::to_string(info.size) + "-byte image does not fit a " +
                        std::to_string(slot_size) + "-byte slot"};
  }
  generation = o.generation.value_or(info.generation);
  if (o.generation) {
    put_le32(image, generation_offset, generation);
    put_le32(image, image.size() - 4, core::crc32(image.data(), image.size() - 4));
  }
  slot = image;
  slot.resize(slot_size, 0xFF);
  return {};
}

std::string slot_as_c_array(const std::vector<std::uint8_t>& slot, const std::string& origin, std::uint32_t generation) {
  std::string c = "/* Flash slot image from " + origin + " by rprime export-table: generation " +
                  std::to_string(generation) + ", " + std::to_string(slot.size()) + " bytes. */\n" +
                  "#include <stdint.h>\n\nconst uint8_t rprime_policy_slot[" + std::to_string(slot.size()) + "] = {\n";
  char hex[8];
  for (std::size_t i = 0; i < slot.size(); ++i) {
    if (i % 16 == 0) c += "  ";
    std::snprintf(hex, sizeof hex, "0x%02x,", slot[i]);
    c += hex;
    c += (i % 16 == 15 || i + 1 == slot.size()) ? "\n" : " ";
  }
  return c + "};\n";
}

posix::result<void> export_table(const export_options& o, std::uint32_t& generation, std::size_t* slot_bytes) {
  const run_files files{{{"POLICY", o.policy}}, {{"OUT", o.out}, {"OUT.c", o.out + ".c"}}};
  if (auto s = check_run_files(files); !s) return s;
  std::vector<std::uint8_t> slot;
  if (auto s = build_slot_image(o, slot, generation); !s) return s;
  if (slot_bytes != nullptr) *slot_bytes = slot.size();
  if (auto s = posix::write_file_atomic(o.out, slot); !s) return s;
  const std::string c = slot_as_c_array(slot, o.policy, generation);
  return posix::write_file_atomic(o.out + ".c", std::vector<std::uint8_t>(c.begin(), c.end()));
}

}  // namespace rprime::host
