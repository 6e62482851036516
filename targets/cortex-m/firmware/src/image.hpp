// What the two firmware mains (main_board.cpp: the board image,
// main_qemu.cpp: the loop against the scripted robot) set up alike: the
// learner the image runs, its app type, and the NOR flash it saves to.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rprime/firmware/app.hpp"

// The NORFAKE region of ld/firmware.ld (64 KiB, outside the RAM budget):
// the NOR fake's bytes. Under QEMU it is PSRAM at 0x21000000, which
// targets/cortex-m/run-board --flash backs with a file and a slot image may
// be preloaded into.
extern "C" std::uint8_t __nor_fake_start[];

// The learner this image runs: RPRIME_FIRMWARE_LEARNER (the build's
// rprime_firmware*_roaming images define it roaming_learner), else the paper's.
#ifndef RPRIME_FIRMWARE_LEARNER
#define RPRIME_FIRMWARE_LEARNER paper_learner
#endif

namespace rprime::firmware::image {

using app_type = basic_app<RPRIME_FIRMWARE_LEARNER>;

// The flash: two sectors of one slot each (the store's A/B pair).
inline constexpr std::size_t nor_sector = app_type::slot_bytes;
inline constexpr std::size_t nor_sectors = 2;
inline std::uint8_t* const nor_base = __nor_fake_start;

}  // namespace rprime::firmware::image
