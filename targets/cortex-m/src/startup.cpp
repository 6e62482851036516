// Vector table, reset handler and fault handlers for the Cortex-M targets.
// The linker script (ld/sections.ld) places the initial stack pointer
// before the table in .rprime_vectors.
#include <cstdint>
#include <cstring>

#include "rprime/cortex_m/runtime.hpp"
#include "rprime/cortex_m/semihosting.hpp"

extern "C" {
// Linker-script symbols (ld/sections.ld).
extern std::uint32_t __data_load[];
extern std::uint32_t __data_start[];
extern std::uint32_t __data_end[];
extern std::uint32_t __bss_start[];
extern std::uint32_t __bss_end[];
extern std::uint32_t __stack_limit[];
extern std::uint32_t __stack_top[];
extern char __stack_size[];  // an absolute symbol: its address is the size

void __libc_init_array();
// The program's main(); C++ forbids calling ::main, so bind another name
// to its symbol.
int rprime_program_main(int argc, char** argv) asm("main");

// -nostartfiles drops crti/crtn/crtbegin: provide what they would.
void _init() {}
void _fini() {}
void* __dso_handle = nullptr;

[[noreturn]] void rprime_reset_handler();
extern std::uint32_t __vectors_start[];
extern std::uint32_t __text_end[];

[[noreturn]] void rprime_fault_handler();
void rprime_fault_entry(std::uint32_t* frame, std::uint32_t exc_return);
[[noreturn]] void rprime_fault_report(const std::uint32_t* frame, std::uint32_t exc_return);
// SysTick: a program that uses it (e.g. a millisecond clock) defines this;
// otherwise a SysTick interrupt is a fault.
void rprime_systick_handler();
// NMI (the MPS2 watchdog's interrupt): the board firmware defines this;
// otherwise an NMI is a fault.
void rprime_nmi_handler();
}

namespace {

constexpr std::uint32_t stack_paint = 0xA5A5A5A5u;
constexpr int max_args = 16;

char* argv_storage[max_args + 1];

using handler = void (*)();

// Exception numbers 1..15, then 32 external interrupts (none is used: each
// points at the fault handler so a stray interrupt fails a test run).
[[gnu::used, gnu::section(".rprime_vectors")]] const handler vectors[15 + 32] = {
    rprime_reset_handler,  // 1 reset
    rprime_nmi_handler,    // 2 NMI
    rprime_fault_handler,  // 3 HardFault
    rprime_fault_handler,  // 4 MemManage
    rprime_fault_handler,  // 5 BusFault
    rprime_fault_handler,  // 6 UsageFault
    nullptr, nullptr, nullptr, nullptr,
    rprime_fault_handler,  // 11 SVCall
    rprime_fault_handler,  // 12 DebugMonitor
    nullptr,
    rprime_fault_handler,  // 14 PendSV
    rprime_systick_handler,  // 15 SysTick
    rprime_fault_handler, rprime_fault_handler, rprime_fault_handler, rprime_fault_handler,
    rprime_fault_handler, rprime_fault_handler, rprime_fault_handler, rprime_fault_handler,
    rprime_fault_handler, rprime_fault_handler, rprime_fault_handler, rprime_fault_handler,
    rprime_fault_handler, rprime_fault_handler, rprime_fault_handler, rprime_fault_handler,
    rprime_fault_handler, rprime_fault_handler, rprime_fault_handler, rprime_fault_handler,
    rprime_fault_handler, rprime_fault_handler, rprime_fault_handler, rprime_fault_handler,
    rprime_fault_handler, rprime_fault_handler, rprime_fault_handler, rprime_fault_handler,
    rprime_fault_handler, rprime_fault_handler, rprime_fault_handler, rprime_fault_handler,
};

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Splits the semihosting command line ("<program> <arg> ...", arguments
// %XX-encoded by toolchain/qemu-cortex-m) into argv, in place.
int parse_command_line(char* line, char** argv) {
  int argc = 0;
  char* in = line;
  while (*in != '\0' && argc < max_args) {
    while (*in == ' ') ++in;
    if (*in == '\0') break;
    argv[argc++] = in;
    char* out = in;
    while (*in != '\0' && *in != ' ') {
      const int hi = in[0] == '%' ? hex_digit(in[1]) : -1;
      const int lo = hi >= 0 ? hex_digit(in[2]) : -1;
      if (lo >= 0) {
        *out++ = static_cast<char>(hi * 16 + lo);
        in += 3;
      } else {
        *out++ = *in++;
      }
    }
    if (*in == ' ') ++in;
    *out = '\0';
  }
  argv[argc] = nullptr;
  while (*in == ' ') ++in;
  return *in == '\0' ? argc : -1;  // -1: more than max_args arguments
}

void put_hex(char* out, std::uint32_t v) {
  for (int i = 7; i >= 0; --i) {
    out[i] = "0123456789abcdef"[v & 0xFu];
    v >>= 4;
  }
}

std::uint32_t current_ipsr() {
  std::uint32_t ipsr;  // NOLINT(cppcoreguidelines-init-variables): written by the asm below
  asm volatile("mrs %0, ipsr" : "=r"(ipsr));
  return ipsr & 0x1FFu;
}

// A HardFault on a semihosting BKPT 0xAB that nobody answered (a board
// without a debugger): marks semihosting absent and resumes after the BKPT
// with r0 = -1, the call's error. Reads the instruction only if the stacked
// PC lies in .text, so a fault on a wild PC is reported, not made worse.
bool absorb_semihosting_trap(std::uint32_t* frame) {
  if (current_ipsr() != 3) return false;
  const std::uint32_t pc = frame[6];
  if (pc < reinterpret_cast<std::uint32_t>(__vectors_start) || pc + 2 > reinterpret_cast<std::uint32_t>(__text_end)) {
    return false;
  }
  if (*reinterpret_cast<const volatile std::uint16_t*>(pc) != 0xBEABu) return false;
#if defined(__ARM_ARCH_7M__) || defined(__ARM_ARCH_7EM__)
  *reinterpret_cast<volatile std::uint32_t*>(0xE000ED2Cu) = 1u << 31;  // HFSR.DEBUGEVT, write-one-to-clear
#endif
  rprime::cortex_m::semihosting::mark_absent();
  frame[0] = 0xFFFFFFFFu;
  frame[6] = pc + 2;
  return true;
}

[[gnu::always_inline]] inline std::uint32_t current_sp() {
  std::uint32_t sp;  // NOLINT(cppcoreguidelines-init-variables): written by the asm below
  asm volatile("mov %0, sp" : "=r"(sp));
  return sp;
}

}  // namespace

void rprime_reset_handler() {
#if defined(__ARM_FP)
  // CPACR: full access to CP10/CP11 before any floating-point instruction.
  auto* const cpacr = reinterpret_cast<volatile std::uint32_t*>(0xE000ED88u);
  *cpacr = *cpacr | (0xFu << 20);
  asm volatile("dsb\n\tisb" ::: "memory");
#endif
  for (std::uint32_t *src = __data_load, *dst = __data_start; dst < __data_end;) *dst++ = *src++;
  for (std::uint32_t* p = __bss_start; p < __bss_end; ++p) *p = 0;
  // Paint the stack below the current frame for stack_high_water().
  const std::uint32_t sp = current_sp() - 64;
  for (volatile std::uint32_t* p = __stack_limit; reinterpret_cast<std::uint32_t>(p) < sp; ++p) {
    *p = stack_paint;
  }

  rprime_target_init();
  __libc_init_array();
  char** const argv = argv_storage;
  int argc = 0;
  const auto line = rprime::cortex_m::semihosting::command_line(rprime_cmdline, rprime_cmdline_size);
  if (!line.ok() && rprime::cortex_m::semihosting::present()) {
    // Running with some arguments silently dropped could pass wrongly.
    rprime::cortex_m::semihosting::write0("startup: command line longer than rprime_cmdline\n");
    rprime::cortex_m::semihosting::exit(2);
  }
  if (line.value_or(0) > 0) argc = parse_command_line(rprime_cmdline, argv);
  if (argc < 0) {
    rprime::cortex_m::semihosting::write0("startup: more than 16 arguments\n");
    rprime::cortex_m::semihosting::exit(2);
  }
  if (argc == 0) {
    static char program[] = "program";
    argv[0] = program;
    argv[1] = nullptr;
    argc = 1;
  }
  const int status = rprime_program_main(argc, argv);
  rprime_target_fini(status);
  rprime::cortex_m::semihosting::exit(status);
}

// Passes the stacked exception frame (MSP or PSP, per EXC_RETURN bit 2)
// to rprime_fault_entry, with LR still EXC_RETURN (so its return is the
// exception return). Thumb-1 only, so it assembles for armv6-m.
[[gnu::naked]] void rprime_fault_handler() {
  asm volatile(
      "movs r0, #4\n\t"
      "mov r1, lr\n\t"
      "tst r0, r1\n\t"
      "beq 1f\n\t"
      "mrs r0, psp\n\t"
      "b 2f\n"
      "1:\n\t"
      "mrs r0, msp\n"
      "2:\n\t"
      "ldr r2, =rprime_fault_entry\n\t"
      "bx r2\n\t"
      ".ltorg");
}

// Returns (the exception return) only after absorbing an unanswered
// semihosting call; any other fault is reported.
void rprime_fault_entry(std::uint32_t* frame, std::uint32_t exc_return) {
  if (absorb_semihosting_trap(frame)) return;
  rprime_fault_report(frame, exc_return);
}

// Default SysTick handler: a tail jump (LR still holds EXC_RETURN).
[[gnu::weak, gnu::naked]] void rprime_systick_handler() {
  asm volatile(
      "ldr r0, =rprime_fault_handler\n\t"
      "bx r0\n\t"
      ".ltorg");
}

// Default NMI handler: a tail jump, as for SysTick.
[[gnu::weak, gnu::naked]] void rprime_nmi_handler() {
  asm volatile(
      "ldr r0, =rprime_fault_handler\n\t"
      "bx r0\n\t"
      ".ltorg");
}

// The program supplies its own to stop the motors (runtime.hpp).
[[gnu::weak]] void rprime_target_on_fault() {}

void rprime_fault_report(const std::uint32_t* frame, std::uint32_t exc_return) {
  rprime_target_on_fault();  // first: the report's semihosting may never return on a board
  static const char* const names[] = {"?", "reset", "NMI", "HardFault", "MemManage", "BusFault", "UsageFault"};
  const std::uint32_t n = current_ipsr();
  const char* name = n < 7 ? names[n] : "unexpected exception";
  char line[] = "\nfault: exception xxxxxxxx pc xxxxxxxx lr xxxxxxxx exc_return xxxxxxxx cfsr xxxxxxxx\n";
  put_hex(line + 18, n);
  put_hex(line + 30, frame[6]);
  put_hex(line + 42, frame[5]);
  put_hex(line + 62, exc_return);
#if defined(__ARM_ARCH_7M__) || defined(__ARM_ARCH_7EM__)
  put_hex(line + 76, *reinterpret_cast<volatile std::uint32_t*>(0xE000ED28u));
#else
  std::memcpy(line + 76, "n/a     ", 8);
#endif
  rprime::cortex_m::semihosting::write0(line);
  rprime::cortex_m::semihosting::write0(name);
  rprime::cortex_m::semihosting::write0("\n");
  rprime::cortex_m::semihosting::exit(rprime::cortex_m::exit_fault);
}

namespace rprime::cortex_m {

std::size_t stack_size() { return reinterpret_cast<std::size_t>(__stack_size); }

std::size_t stack_high_water() {
  const volatile std::uint32_t* p = __stack_limit;
  while (p < __stack_top && *p == stack_paint) ++p;
  return static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(__stack_top) -
                                  reinterpret_cast<std::uintptr_t>(p));
}

}  // namespace rprime::cortex_m
