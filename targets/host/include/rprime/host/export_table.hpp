// `rprime export-table`: turns a policy file trained on the host into a
// flash image for one of the Cortex-M firmware's two slots, plus the same
// bytes as a C array.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rprime/host/atomic_file.hpp"

namespace rprime::host {

// The firmware's slot (NOR sector) size, bytes.
inline constexpr std::size_t default_slot_size = 2048;

// What `rprime export-table` converts, and how.
struct export_options {
  std::string policy;                      // input policy file (the paper's 65-state agent)
  std::string out;                         // slot image; the C array goes to out + ".c"
  std::optional<std::uint32_t> generation; // replaces the image's generation (CRC recomputed)
  std::size_t slot_size = default_slot_size;  // slot bytes (the image is padded with 0xFF)
};

// Builds the slot: the validated policy image (generation replaced when
// asked, CRC-32 recomputed), padded with 0xFF (erased NOR) to slot_size.
// Fails, naming the file, when the policy is not a valid image for the
// firmware's agent or does not fit the slot.
file_status build_slot_image(const export_options& o, std::vector<std::uint8_t>& slot, std::uint32_t& generation);

// The C source defining `const uint8_t rprime_policy_slot[N]` with `slot`.
std::string slot_as_c_array(const std::vector<std::uint8_t>& slot, const std::string& origin, std::uint32_t generation);

// Writes out (atomically) and out + ".c". Returns the first failure.
file_status export_table(const export_options& o, std::uint32_t& generation);

}  // namespace rprime::host
