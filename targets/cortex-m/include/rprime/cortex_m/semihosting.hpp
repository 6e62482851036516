// ARM semihosting calls (BKPT 0xAB) used by the QEMU test runs and the
// firmware's host-side console. They trap into the debugger/QEMU and stop
// the core until it answers: never call them from an ISR that has a
// deadline. On a board without a debugger the BKPT escalates to a
// HardFault: the first such call (the startup's SYS_GET_CMDLINE) is
// absorbed by the fault handler, present() turns false, and from then on
// every call returns at once (an error) without a BKPT.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rprime/core/status.hpp"

namespace rprime::cortex_m {

// Exit statuses reserved by the runtime (toolchain/qemu-cortex-m maps them).
inline constexpr int exit_panic = 253;  // rprime::core::panic
inline constexpr int exit_fault = 254;  // HardFault/MemManage/BusFault/UsageFault/NMI

namespace semihosting {

// False once a call has trapped with nobody to answer (no debugger, no
// QEMU semihosting): the calls below then do nothing and return errors.
bool present();
// For the fault handler, after it absorbed an unanswered BKPT 0xAB.
void mark_absent();

// Writes a NUL-terminated string to the host's stdout (SYS_WRITE0).
void write0(const char* s);

// Writes n bytes to the host's stdout. Returns: the number written.
std::size_t write_stdout(const char* s, std::size_t n);

// Copies the program's command line (NUL-terminated) into buf.
// Returns: its length without the NUL (0: none); out_of_range when the
// host refuses it, e.g. because it does not fit into `size` bytes.
core::result<std::size_t> command_line(char* buf, std::size_t size);

// Writes data[0, n) to the host file `path` (created or truncated).
// Returns: ok; io_error if the host refused (no such directory, no
// semihosting file access).
core::status write_file(const char* path, const std::uint8_t* data, std::size_t n);

// Ends the program with `status` as the emulator's exit code
// (SYS_EXIT_EXTENDED, so a non-zero status is never lost). Without
// semihosting (present() false) it parks the core in a loop.
[[noreturn]] void exit(int status);

}  // namespace semihosting
}  // namespace rprime::cortex_m
