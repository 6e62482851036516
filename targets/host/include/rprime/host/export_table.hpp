// `rprime export-table`: turns a policy file trained on the host into a
// flash image for one of the Cortex-M firmware's two slots, plus the same
// bytes as a C array.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rprime/posix/files.hpp"

namespace rprime::host {

// The firmware's slot (NOR sector) bytes for a table of `state_count`
// rows: store::slot_bytes_for, the constant the firmware's slots follow
// (1280 for the paper's 65 states, 3328 for the roaming learner's 195).
std::size_t firmware_slot_bytes(std::uint16_t state_count);

// What `rprime export-table` converts, and how.
struct export_options {
  std::string policy;                      // input policy file (a firmware's learner: 65 or 195 states)
  std::string out;                         // slot image; the C array goes to out + ".c"
  std::optional<std::uint32_t> generation; // replaces the image's generation (CRC recomputed)
  std::size_t slot_size = 0;  // slot bytes (the image is padded with 0xFF); 0: firmware_slot_bytes
};

// Builds the slot: the validated policy image (generation replaced when
// asked, CRC-32 recomputed), padded with 0xFF (erased NOR) to slot_size.
// Fails, naming the file, when the policy is not a valid image of a
// learner a firmware image runs (the paper's three-signal encoder, or the
// roaming learner's turn-memory encoder) or does not fit the slot.
posix::result<void> build_slot_image(const export_options& o, std::vector<std::uint8_t>& slot,
                                     std::uint32_t& generation);

// The C source defining `const uint8_t rprime_policy_slot[N]` with `slot`.
std::string slot_as_c_array(const std::vector<std::uint8_t>& slot, const std::string& origin, std::uint32_t generation);

// Writes out (atomically) and out + ".c"; `slot_bytes` (if given) gets the
// slot's size. Returns the first failure.
posix::result<void> export_table(const export_options& o, std::uint32_t& generation, std::size_t* slot_bytes = nullptr);

}  // namespace rprime::host
