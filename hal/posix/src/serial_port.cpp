// The only file in rprime that includes <termios.h>.
#include "rprime/posix/serial_port.hpp"

#include <fcntl.h>
#include <linux/magic.h>
#include <sys/stat.h>
#include <sys/vfs.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>

namespace rprime::posix {
namespace {

struct baud_entry {
  std::uint32_t rate;
  speed_t code;
};
constexpr baud_entry bauds[] = {
    {50, B50},         {75, B75},         {110, B110},       {134, B134},       {150, B150},
    {200, B200},       {300, B300},       {600, B600},       {1200, B1200},     {1800, B1800},
    {2400, B2400},     {4800, B4800},     {9600, B9600},     {19200, B19200},   {38400, B38400},
    {57600, B57600},   {115200, B115200}, {230400, B230400}, {460800, B460800}, {500000, B500000},
    {576000, B576000}, {921600, B921600}, {1000000, B1000000}, {1500000, B1500000},
    {2000000, B2000000}, {3000000, B3000000}, {4000000, B4000000},
};

bool baud_code(std::uint32_t baud, speed_t& out) {
  for (const auto& b : bauds) {
    if (b.rate == baud) {
      out = b.code;
      return true;
    }
  }
  return false;
}

// Raw 8N1, no flow control, receiver on, modem lines ignored; reads return
// at once (VMIN = VTIME = 0).
int make_raw(int fd, speed_t speed) {
  termios t{};
  if (::tcgetattr(fd, &t) != 0) return -1;
  ::cfmakeraw(&t);
  t.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS);
  t.c_cflag |= CS8 | CLOCAL | CREAD;
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (::cfsetispeed(&t, speed) != 0 || ::cfsetospeed(&t, speed) != 0) return -1;
  return ::tcsetattr(fd, TCSANOW, &t);
}

// Follows the symlinks from `path` (at most 40, the kernel's limit).
// Returns: true if `path` is a readable symlink chain; then `target` is
// the file it ends at and `made` the st_mtim of its last link (the one
// naming `target`).
bool last_link(const std::string& path, std::string& target, timespec& made) {
  std::string at = path;
  bool link = false;
  for (int hops = 0; hops < 40; ++hops) {
    struct stat st{};
    if (::lstat(at.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) break;
    char to[PATH_MAX];
    const ssize_t n = ::readlink(at.c_str(), to, sizeof to);
    if (n <= 0 || static_cast<std::size_t>(n) == sizeof to) return false;
    link = true;
    made = st.st_mtim;
    const std::string next(to, static_cast<std::size_t>(n));
    const std::size_t slash = at.rfind('/');
    if (next[0] == '/' || slash == std::string::npos) {
      at = next;
    } else {
      at.resize(slash + 1);  // a relative target is relative to the link's directory
      at += next;
    }
  }
  target = at;
  return link;
}

// true if `a` is strictly later than `b`.
bool later(const timespec& a, const timespec& b) {
  return a.tv_sec != b.tv_sec ? a.tv_sec > b.tv_sec : a.tv_nsec > b.tv_nsec;
}

// true if `dev` is a character device on devpts whose inode changed after
// `made` (so it is not the terminal a link made at `made` named).
bool newer_pts(const struct stat& dev, const struct statfs& fs, const timespec& made) {
  return S_ISCHR(dev.st_mode) && fs.f_type == DEVPTS_SUPER_MAGIC && later(dev.st_ctim, made);
}

// newer_pts() for the file at `path` / the open descriptor `fd`; false if
// it cannot be examined.
bool newer_pts(const std::string& path, const timespec& made) {
  struct stat st{};
  struct statfs fs{};
  return ::stat(path.c_str(), &st) == 0 && ::statfs(path.c_str(), &fs) == 0 && newer_pts(st, fs, made);
}
bool newer_pts(int fd, const timespec& made) {
  struct stat st{};
  struct statfs fs{};
  return ::fstat(fd, &st) == 0 && ::fstatfs(fd, &fs) == 0 && newer_pts(st, fs, made);
}

}  // namespace

bool baud_supported(std::uint32_t baud) {
  speed_t s{};
  return baud_code(baud, s);
}

core::status serial_port::open(const std::string& path, std::uint32_t baud) {
  stale_target_.clear();
  bad_baud_ = 0;
  speed_t speed{};
  if (!baud_code(baud, speed)) {
    bad_baud_ = baud;
    return core::status::invalid_argument;
  }
  close();
  path_ = path;
  baud_ = baud;
  // The link's time is read before the device is opened: if the link is
  // replaced in between, the check below refuses a fresh device and the
  // next open() attaches, never the other way round.
  std::string target;
  timespec made{};
  const bool link = last_link(path, target, made);
  if (link && newer_pts(target, made)) {
    stale_target_ = target;
    return core::status::not_found;
  }
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    set_errno(e);
    return e == ENOENT ? core::status::not_found : core::status::io_error;
  }
  if (link && newer_pts(fd, made)) {  // the link changed after last_link()
    ::close(fd);
    stale_target_ = target;
    return core::status::not_found;
  }
  if (!::isatty(fd)) {
    ::close(fd);
    return core::status::invalid_argument;
  }
  if (make_raw(fd, speed) != 0) {
    set_errno(errno);
    ::close(fd);
    return core::status::io_error;
  }
  ::tcflush(fd, TCIOFLUSH);
  reset(fd, fd_kind::tty);
  return core::status::ok;
}

std::string serial_port::open_failure(core::status s) const {
  if (bad_baud_ != 0) return "baud rate " + std::to_string(bad_baud_) + " not supported";
  if (!stale_target_.empty()) {
    return "stale link: " + path_ + " -> " + stale_target_ +
           " was made before that terminal existed (the simulator that made it is gone); remove it or restart "
           "rprime-sim";
  }
  if (s == core::status::not_found) return "no such device";
  if (s == core::status::invalid_argument) return "not a serial device or terminal";
  return "cannot open (errno " + std::to_string(last_errno()) + ": " + std::strerror(last_errno()) + ")";
}

void serial_port::set_auto_reopen(const hal::clock* clock, hal::millis interval_ms) {
  clock_ = clock;
  interval_ms_ = interval_ms;
}

bool serial_port::ready() {
  if (is_open() && !hung_up()) return true;
  if (clock_ == nullptr || path_.empty()) return is_open();
  const hal::millis now = clock_->now_ms();
  if (tried_ && hal::elapsed_ms(last_try_ms_, now) < interval_ms_) return false;
  tried_ = true;
  last_try_ms_ = now;
  if (open(path_, baud_) != core::status::ok) return false;
  ++reopens_;
  return true;
}

core::result<std::size_t> serial_port::do_write(const std::uint8_t* data, std::size_t n) {
  if (!ready()) return core::status::link_down;
  return fd_stream::do_write(data, n);
}

core::result<std::size_t> serial_port::do_read(std::uint8_t* buf, std::size_t n) {
  if (!ready()) return core::status::link_down;
  return fd_stream::do_read(buf, n);
}

pty_pair::~pty_pair() {
  if (!link_.empty()) ::unlink(link_.c_str());
  if (slave_fd_ >= 0) ::close(slave_fd_);
}

core::status pty_pair::open(const std::string& link) {
  const int m = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (m < 0) return core::status::io_error;
  const char* name = nullptr;
  if (::grantpt(m) != 0 || ::unlockpt(m) != 0 || (name = ::ptsname(m)) == nullptr) {
    ::close(m);
    return core::status::io_error;
  }
  slave_path_ = name;
  const int s = ::open(slave_path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (s < 0 || make_raw(s, B9600) != 0) {
    if (s >= 0) ::close(s);
    ::close(m);
    return core::status::io_error;
  }
  if (!link.empty()) {
    struct stat st{};
    if (::lstat(link.c_str(), &st) == 0) {
      if (!S_ISLNK(st.st_mode)) {
        ::close(s);
        ::close(m);
        return core::status::invalid_argument;
      }
      ::unlink(link.c_str());
    }
    if (::symlink(slave_path_.c_str(), link.c_str()) != 0) {
      ::close(s);
      ::close(m);
      return core::status::io_error;
    }
    link_ = link;
  }
  slave_fd_ = s;
  reset(m, fd_kind::pty_master);
  return core::status::ok;
}

}  // namespace rprime::posix
