// Serial devices and pseudo-terminals (termios). serial_port opens a
// /dev/tty* device or a pty slave raw 8N1 at a given baud rate (9600 by
// default, the Pioneer 1's); pty_pair creates a pseudo-terminal for a
// simulated robot. Host / embedded Linux only.
#pragma once

#include <cstdint>
#include <string>

#include "rprime/core/status.hpp"
#include "rprime/hal/clock.hpp"
#include "rprime/posix/fd_stream.hpp"

namespace rprime::posix {

// Returns: true if `baud` is a rate termios supports here (50 .. 4000000).
bool baud_supported(std::uint32_t baud);

// A serial device (a UART through termios, or a pty slave) as a byte stream.
class serial_port final : public fd_stream {
 public:
  serial_port() = default;

  // Opens `path` non-blocking, raw 8N1, no flow control, at `baud`, and
  // discards stale input. UNCONFIRMED: a PSOS robot at any rate but 9600.
  //
  // Refuses a stale link: a symlink (or chain) whose last link names a
  // device on devpts (/dev/pts/N) with st_ctim later than that link's
  // st_mtim (nanoseconds) was made for an earlier pty with that number; its
  // maker (e.g. a SIGKILLed rprime-sim) is gone and the kernel gave the
  // number to someone else. The test is sound because devpts sets a slave's
  // ctime when the master is opened (posix_openpt), grantpt/unlockpt run
  // before ptsname() names it (so before any link to it), and tty reads and
  // writes touch only atime/mtime: a link made for a pty is never older
  // than the pty's ctime. It runs before open(2) and again on the opened
  // descriptor, before any termios call or flush, so a foreign terminal is
  // never changed. Also read as stale: a chmod/chown of the pty after the
  // link was made (e.g. `mesg`), or the wall clock stepping back between
  // the pty and the link (remake the link). Plain device paths and links to
  // anything not on devpts open as before.
  //
  // Returns: ok; invalid_argument for an unsupported baud or a path that
  // is not a terminal; not_found if it does not exist or is a stale link
  // (stale_target() tells them apart); io_error otherwise (last_errno()
  // says why).
  core::status open(const std::string& path, std::uint32_t baud = 9600);
  // The device a stale link named (e.g. /dev/pts/7) when the last open()
  // refused it; empty otherwise.
  [[nodiscard]] const std::string& stale_target() const { return stale_target_; }
  // Why the last open() returned `s` (not ok), as text to follow "PATH: ",
  // e.g. "no such device" or "stale link: PATH -> /dev/pts/7 was made ...".
  [[nodiscard]] std::string open_failure(core::status s) const;
  // Closes the device.
  void close() { reset(-1, fd_kind::tty); }

  // After a hang-up (e.g. the simulator owning the pty went away), read()
  // and write() try to reopen the same path at most every `interval_ms` on
  // `clock`, returning link_down until it works (a stale link is never
  // attached: the reopen succeeds once its maker replaces it). nullptr
  // turns this off.
  void set_auto_reopen(const hal::clock* clock, hal::millis interval_ms = 250);
  // Successful automatic reopens so far.
  [[nodiscard]] std::uint32_t reopens() const { return reopens_; }
  // The device path given to open().
  [[nodiscard]] const std::string& path() const { return path_; }
  // The rate given to open().
  [[nodiscard]] std::uint32_t baud() const { return baud_; }

 private:
  core::result<std::size_t> do_write(const std::uint8_t* data, std::size_t n) override;
  core::result<std::size_t> do_read(std::uint8_t* buf, std::size_t n) override;
  bool ready();

  std::string path_;
  std::string stale_target_;
  std::uint32_t bad_baud_ = 0;  // the rate the last open() refused, 0 if none
  std::uint32_t baud_ = 9600;
  const hal::clock* clock_ = nullptr;
  hal::millis interval_ms_ = 250;
  hal::millis last_try_ms_ = 0;
  bool tried_ = false;
  std::uint32_t reopens_ = 0;
};

// A pseudo-terminal whose master side is this stream (the robot's end).
// The slave side is configured raw and held open so the master never sees
// EIO between clients; a client opens slave_path() with serial_port.
class pty_pair final : public fd_stream {
 public:
  pty_pair() = default;
  ~pty_pair() override;
  pty_pair(const pty_pair&) = delete;  // owns a descriptor
  pty_pair& operator=(const pty_pair&) = delete;

  // Creates the pair; with a non-empty `link`, also a symlink link ->
  // slave path (an existing symlink there is replaced; any other file is
  // an error). Returns: ok; invalid_argument if `link` exists and is not a
  // symlink; io_error otherwise.
  core::status open(const std::string& link = {});
  // The slave device path (e.g. /dev/pts/3), for a client to open.
  [[nodiscard]] const std::string& slave_path() const { return slave_path_; }
  // The symlink made by open(link), empty if none.
  [[nodiscard]] const std::string& link_path() const { return link_; }

 private:
  std::string slave_path_;
  std::string link_;
  int slave_fd_ = -1;
};

}  // namespace rprime::posix
