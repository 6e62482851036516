// Saved tables: the core's policy image (core/policy_image.hpp) in a file,
// written atomically. A file that is not a valid image for this
// controller is refused with a message naming the file and the problem.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "rprime/core/policy_image.hpp"
#include "rprime/posix/files.hpp"
#include "rprime/experiment/phase_runner.hpp"

namespace rprime::host {

// Saves `c`'s image to `path` (atomic: temp file, fsync, rename, fsync dir).
posix::result<void> save_policy(const std::string& path, const experiment::runtime_controller& c, std::uint32_t generation = 0);

// Validates `path` and, when it is a good image for this controller,
// replaces c's table and ρ (hyperparameters stay as configured; see the
// core's resume rule). On failure `c` is untouched and the message says
// what is wrong with the file (truncated, not an image, CRC mismatch,
// made for another encoder/state count/version). `info` (optional)
// receives what the image says about itself.
posix::result<void> load_policy(const std::string& path, experiment::runtime_controller& c, core::image_info* info = nullptr);

// Reads and validates only, for the encoder the image says it was made
// with (either of encoder_kind): what the image says about itself.
posix::result<core::image_info> inspect_policy(const std::string& path);

// Builds the controller the image was saved from (its encoder, its whole
// agent_config including the variant fields, its bands) and loads the
// table and ρ into it: what `rprime eval/run --table` replays. `info`
// receives what the image says about itself. On failure the message names
// the problem.
posix::result<std::unique_ptr<experiment::runtime_controller>> load_policy_as_saved(const std::string& path, core::image_info& info);

}  // namespace rprime::host
