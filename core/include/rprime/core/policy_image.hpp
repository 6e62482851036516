// Policy image: the learned table + ρ + the configuration that shaped them,
// as bytes in a caller-provided buffer (flash slot, file, CAN transfer).
//
// Format versions 1 and 2, every field little-endian on every target
// (version 2 = version 1 + 16 header bytes for the fields beyond the paper):
//   off size field
//     0  4   magic 0x49505052 (bytes "RPPI")
//     4  2   format version (1 or 2)
//     6  2   header size in bytes (88 in version 1, 104 in version 2)
//     8  4   total image size in bytes (header + table + 4)
//    12  4   generation counter (the firmware's two flash slots: the valid
//            image with the higher generation wins)
//    16  1   encoder id (three_signal_encoder 1, seven_signal_encoder 2)
//    17  1   table value fractional bits (16: q16)
//    18  2   state count
//    20  1   action count (4)
//    21  1   algorithm        22  1  phi_source
//    23  1   ρ fractional bits (32: acc32)
//    24  4×5 alpha, beta, epsilon, gamma (q30 raw), seed
//    44  4×5 rewards forward, spin_right, spin_left, backward, bump (q16 raw)
//    64  2×3 band boundaries (mm)        70  2×3 band half-widths (mm)
//    76  4   table updates at save time
//    80  8   ρ (acc32 raw, int64)
//   version 2 only:
//    88  1   phi_power      89  1  interpolate (0/1)   90  1  prune   91  1  0
//    92  4   rho_init (q16 raw)   96  4  beta_anneal   100  4  eta (q30 raw)
//   header  4×state_count×4  table, row-major [state][action], q16 raw int32
//   end  4   CRC-32 (crc32.hpp) of every preceding byte
// The first 12 bytes (magic, version, header size, total size) mean the
// same in every version. save_image writes version 1 whenever the
// configuration has every version-2 field at its default and a paper
// algorithm (R, R', Q, Q'), so paper images are byte-identical to older
// builds' and old readers load them; otherwise version 2. Both load;
// version 1 images read as the defaults of the version-2 fields.
//
// Load checks, in order: shorter than 12 bytes or than its total size ->
// truncated; bad magic, total size smaller than a header, CRC mismatch or
// an impossible ρ (outside the q16 range in Q31.32, where the step clamps
// it; or, in version 2, an interpolate byte other than 0/1), or a
// configuration or bands that validate() refuses (e.g. alpha 0, epsilon > 1,
// an unknown algorithm, zero bands) -> corrupt;
// an unknown format version, encoder, state count, action count or number
// format -> mismatch.
//
// Resume rule: a loaded image replaces the learned values only (table and
// ρ). The hyperparameters, rewards, seed and bands in force are the ones the
// controller was configured with now; the image's copies are informational
// (inspect_image). A failed load leaves the controller untouched; a
// successful one also forgets the previous state/action (reset_episode).
#pragma once

#include <cstddef>
#include <cstdint>

#include "rprime/core/agent.hpp"
#include "rprime/core/controller.hpp"
#include "rprime/core/fuzzy.hpp"
#include "rprime/core/status.hpp"

namespace rprime::core {

// Image magic (offset 0).
inline constexpr std::uint32_t image_magic = 0x49505052u;
// The newest format version this build writes and reads (it reads 1 too).
inline constexpr std::uint16_t image_version = 2;
// Header bytes before the table in version 1 (paper configurations).
inline constexpr std::size_t image_header_size = 88;
// Header bytes before the table in version 2.
inline constexpr std::size_t image_header_size_v2 = 104;
// Bytes that mean the same in every version (magic .. total size).
inline constexpr std::size_t image_prefix_size = 12;

template <class Encoder>
// Total bytes of a version-1 image for Encoder (paper configurations):
// header + table + CRC.
constexpr std::size_t image_size() {
  return image_header_size + std::size_t{Encoder::state_count} * action_count * 4 + 4;
}
template <class Encoder>
// Total bytes of the largest image for Encoder (version 2).
constexpr std::size_t image_size_max() {
  return image_header_size_v2 + std::size_t{Encoder::state_count} * action_count * 4 + 4;
}
// The version save_image writes for configuration `c` (see above).
std::uint16_t image_version_for(const agent_config& c);
// Total bytes of the image save_image writes for `c` and `state_count` rows.
std::size_t image_size_for(const agent_config& c, std::uint16_t state_count);

// Receives a streamed image (save_image_stream) in order: `n` bytes (at
// most image_chunk_bytes) that belong at `offset` of the image.
// Returns: ok to go on; any other status ends the save with it.
using image_sink = status (*)(void* ctx, std::size_t offset, const std::uint8_t* data, std::size_t n);
// The largest chunk save_image_stream hands to a sink, bytes (its stack buffer).
inline constexpr std::size_t image_chunk_bytes = 64;

// What an image says about itself.
struct image_info {
  std::uint16_t version = 0;  // format version (1 or 2)
  std::uint32_t generation = 0;  // generation counter
  std::uint8_t encoder_id = 0;  // Encoder::id of the saving controller
  std::uint16_t state_count = 0;  // table rows
  agent_config config{};  // as saved: informational only on load
  band_config bands{};    // as saved: informational only on load
  std::uint32_t updates = 0;  // table updates at save time
  acc32 rho{};  // ρ at save time
  std::size_t size = 0;   // total bytes
};

namespace detail {
result<std::size_t> save_image(const agent& a, const band_config& bands, std::uint8_t encoder_id,
                               std::uint32_t generation, std::uint8_t* out, std::size_t capacity);
result<std::size_t> save_image_stream(const agent& a, const band_config& bands, std::uint8_t encoder_id,
                                      std::uint32_t generation, image_sink sink, void* ctx);
result<image_info> inspect_image(const std::uint8_t* data, std::size_t len, std::uint8_t encoder_id,
                                 std::uint16_t state_count);
// inspect_image without the validate() checks of the configuration and
// bands: for naming the field an image gets wrong.
result<image_info> read_image_fields(const std::uint8_t* data, std::size_t len, std::uint8_t encoder_id,
                                     std::uint16_t state_count);
status load_image(agent& a, const std::uint8_t* data, std::size_t len, std::uint8_t encoder_id);
}  // namespace detail

// Writes the image of `c` into out[0, image_size_for(c.config(), ...)):
// image_size<Encoder>() bytes for paper configurations, at most
// image_size_max<Encoder>(). Returns: the number of bytes written;
// out_of_range if capacity is too small (nothing written).
template <class Encoder, telemetry T>
result<std::size_t> save_image(const controller<Encoder, T>& c, std::uint32_t generation, std::uint8_t* out,
                               std::size_t capacity) {
  return detail::save_image(c, c.encoder().fuzzy().config(), Encoder::id, generation, out, capacity);
}

// The same bytes as save_image, handed to `sink` in chunks instead of
// written to a buffer (no image-sized buffer: a firmware programs them
// straight into flash). Returns: the total bytes; invalid_argument for a
// null sink; the sink's error (the chunks after it are not handed on).
template <class Encoder, telemetry T>
result<std::size_t> save_image_stream(const controller<Encoder, T>& c, std::uint32_t generation, image_sink sink,
                                      void* ctx) {
  return detail::save_image_stream(c, c.encoder().fuzzy().config(), Encoder::id, generation, sink, ctx);
}

// Validates an image for this encoder without applying it.
// Returns: its info; truncated, corrupt or mismatch as described above.
template <class Encoder>
result<image_info> inspect_image(const std::uint8_t* data, std::size_t len) {
  return detail::inspect_image(data, len, Encoder::id, Encoder::state_count);
}

// Validates, then replaces c's table and ρ. Returns: ok; truncated,
// corrupt, mismatch (c untouched).
template <class Encoder, telemetry T>
status load_image(controller<Encoder, T>& c, const std::uint8_t* data, std::size_t len) {
  return detail::load_image(c, data, len, Encoder::id);
}

}  // namespace rprime::core
