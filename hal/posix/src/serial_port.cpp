// The only file in rprime that includes <termios.h>.
#include "rprime/posix/serial_port.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>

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

}  // namespace

bool baud_supported(std::uint32_t baud) {
  speed_t s{};
  return baud_code(baud, s);
}

status serial_port::open(const std::string& path, std::uint32_t baud) {
  speed_t speed{};
  if (!baud_code(baud, speed)) return status::invalid_argument;
  close();
  path_ = path;
  baud_ = baud;
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    reset(-1, fd_kind::tty);
    return e == ENOENT ? status::not_found : status::io_error;
  }
  if (!::isatty(fd)) {
    ::close(fd);
    return status::invalid_argument;
  }
  if (make_raw(fd, speed) != 0) {
    ::close(fd);
    return status::io_error;
  }
  ::tcflush(fd, TCIOFLUSH);
  reset(fd, fd_kind::tty);
  return status::ok;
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
  if (open(path_, baud_) != status::ok) return false;
  ++reopens_;
  return true;
}

result<std::size_t> serial_port::do_write(const std::uint8_t* data, std::size_t n) {
  if (!ready()) return status::link_down;
  return fd_stream::do_write(data, n);
}

result<std::size_t> serial_port::do_read(std::uint8_t* buf, std::size_t n) {
  if (!ready()) return status::link_down;
  return fd_stream::do_read(buf, n);
}

pty_pair::~pty_pair() {
  if (!link_.empty()) ::unlink(link_.c_str());
  if (slave_fd_ >= 0) ::close(slave_fd_);
}

status pty_pair::open(const std::string& link) {
  const int m = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (m < 0) return status::io_error;
  const char* name = nullptr;
  if (::grantpt(m) != 0 || ::unlockpt(m) != 0 || (name = ::ptsname(m)) == nullptr) {
    ::close(m);
    return status::io_error;
  }
  slave_path_ = name;
  const int s = ::open(slave_path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (s < 0 || make_raw(s, B9600) != 0) {
    if (s >= 0) ::close(s);
    ::close(m);
    return status::io_error;
  }
  if (!link.empty()) {
    struct stat st{};
    if (::lstat(link.c_str(), &st) == 0) {
      if (!S_ISLNK(st.st_mode)) {
        ::close(s);
        ::close(m);
        return status::invalid_argument;
      }
      ::unlink(link.c_str());
    }
    if (::symlink(slave_path_.c_str(), link.c_str()) != 0) {
      ::close(s);
      ::close(m);
      return status::io_error;
    }
    link_ = link;
  }
  slave_fd_ = s;
  reset(m, fd_kind::pty_master);
  return status::ok;
}

}  // namespace rprime::posix
