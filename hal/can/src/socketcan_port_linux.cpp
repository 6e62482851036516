// The only file in rprime that includes <linux/can.h> and the socket
// headers (Zephyr can_native_linux_adapt.c style).
#include "rprime/can/socketcan_port.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "rprime/can/messages.hpp"

namespace rprime::can {

static_assert(error_class::tx_timeout == CAN_ERR_TX_TIMEOUT && error_class::lost_arbitration == CAN_ERR_LOSTARB &&
                  error_class::controller == CAN_ERR_CRTL && error_class::protocol == CAN_ERR_PROT &&
                  error_class::transceiver == CAN_ERR_TRX && error_class::no_ack == CAN_ERR_ACK &&
                  error_class::bus_off == CAN_ERR_BUSOFF && error_class::bus_error == CAN_ERR_BUSERROR &&
                  error_class::restarted == CAN_ERR_RESTARTED,
              "messages.hpp error_class must match linux/can/error.h");

socketcan_port::~socketcan_port() { close(); }

void socketcan_port::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

core::status socketcan_port::fail(core::status s, const char* what, int err) {
  if (err != 0) {
    std::snprintf(message_, sizeof message_, "%s: %s: %s", name_[0] != '\0' ? name_ : "can", what,
                  std::strerror(err));
  } else {
    std::snprintf(message_, sizeof message_, "%s: %s", name_[0] != '\0' ? name_ : "can", what);
  }
  return s;
}

core::status socketcan_port::open(const char* ifname, const std::uint32_t* ids, std::size_t count) {
  close();
  message_[0] = '\0';
  name_[0] = '\0';
  bus_off_ = 0;
  down_events_ = 0;
  if (ifname == nullptr || ifname[0] == '\0') return fail(core::status::invalid_argument, "empty interface name", 0);
  const std::size_t len = std::strlen(ifname);
  if (len >= sizeof name_ || len >= IFNAMSIZ) {
    std::snprintf(message_, sizeof message_, "'%.32s...': interface name longer than %d characters", ifname,
                  IFNAMSIZ - 1);
    return core::status::invalid_argument;
  }
  std::memcpy(name_, ifname, len + 1);
  if (count > max_filters || (count > 0 && ids == nullptr)) {
    return fail(core::status::invalid_argument, "too many CAN filters", 0);
  }
  for (std::size_t i = 0; i < count; ++i) {
    if (ids[i] > CAN_SFF_MASK) return fail(core::status::invalid_argument, "filter id is not an 11-bit id", 0);
  }

  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int err = errno;
    if (err == EAFNOSUPPORT || err == EPROTONOSUPPORT) {
      std::snprintf(message_, sizeof message_,
                    "%s: this kernel has no CAN support (socket(AF_CAN, CAN_RAW): %s; try modprobe can-raw)", name_,
                    std::strerror(err));
      return core::status::unsupported;
    }
    return fail(core::status::io_error, "socket(AF_CAN)", err);
  }

  const unsigned index = ::if_nametoindex(name_);
  if (index == 0) {
    const int err = errno;
    ::close(fd);
    if (err == ENODEV || err == ENXIO) return fail(core::status::not_found, "no such CAN interface", 0);
    return fail(core::status::io_error, "if_nametoindex", err);
  }

  can_filter filters[max_filters]{};
  for (std::size_t i = 0; i < count; ++i) {
    filters[i].can_id = ids[i];
    filters[i].can_mask = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;  // exactly this standard data frame
  }
  const can_err_mask_t err_mask = CAN_ERR_MASK;
  // ENOPROTOOPT: a socket layer without CAN_RAW options (qemu-user 7.2):
  // the same filter in user space (do_poll), and no error frames.
  kernel_filters_ = true;
  user_count_ = count;
  for (std::size_t i = 0; i < count; ++i) user_ids_[i] = ids[i];
  if (count > 0 && ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters,
                                static_cast<socklen_t>(count * sizeof(can_filter))) != 0) {
    const int err = errno;
    if (err != ENOPROTOOPT) {
      ::close(fd);
      return fail(core::status::io_error, "setsockopt(CAN_RAW_FILTER)", err);
    }
    kernel_filters_ = false;
  }
  if (kernel_filters_ && ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0) {
    const int err = errno;
    ::close(fd);
    return fail(core::status::io_error, "setsockopt(CAN_RAW_ERR_FILTER)", err);
  }

  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  // sockaddr_can is the documented argument type of bind() for AF_CAN.
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int err = errno;
    ::close(fd);
    if (err == ENODEV) return fail(core::status::not_found, "not a CAN interface", 0);
    return fail(core::status::io_error, "bind", err);
  }
  fd_ = fd;
  return core::status::ok;
}

bool socketcan_port::user_accepts(std::uint32_t can_id) const {
  if ((can_id & (CAN_EFF_FLAG | CAN_ERR_FLAG)) != 0) return false;  // as the kernel filter: standard data frames only
  for (std::size_t i = 0; i < user_count_; ++i) {
    if ((can_id & CAN_SFF_MASK) == user_ids_[i]) return true;
  }
  return false;
}

core::status socketcan_port::open_as(node receiver, const char* ifname) {
  std::uint32_t ids[max_filters]{};
  std::size_t n = 0;
  for (const message_def& m : messages) {
    if (m.sender != receiver && n < max_filters) ids[n++] = m.id;
  }
  return open(ifname, ids, n);
}

core::status socketcan_port::do_send(const hal::can_frame& f) {
  if (fd_ < 0) return fail(core::status::io_error, "port is not open", 0);
  can_frame k{};
  k.can_id = f.extended ? (f.id | CAN_EFF_FLAG) : f.id;
  if (f.error) k.can_id = (f.id & CAN_ERR_MASK) | CAN_ERR_FLAG;
  k.len = f.dlc;
  std::memcpy(k.data, f.data, f.dlc);
  for (;;) {
    const ssize_t n = ::write(fd_, &k, sizeof k);
    if (n == static_cast<ssize_t>(sizeof k)) return core::status::ok;
    if (n >= 0) return fail(core::status::io_error, "short write", 0);
    const int err = errno;
    if (err == EINTR) continue;
    if (err == EAGAIN || err == EWOULDBLOCK || err == ENOBUFS) return core::status::would_block;
    if (err == ENETDOWN || err == ENODEV || err == ENXIO) {
      ++down_events_;
      return fail(core::status::bus_error, "interface is down", err);
    }
    return fail(core::status::io_error, "write", err);
  }
}

core::result<std::size_t> socketcan_port::do_poll(core::ring<hal::can_frame>& rx, hal::millis timeout_ms) {
  if (fd_ < 0) return fail(core::status::io_error, "port is not open", 0);
  if (rx.full()) return std::size_t{0};
  if (timeout_ms > 0) {
    pollfd p{};
    p.fd = fd_;
    p.events = POLLIN;
    const int wait = timeout_ms > 0x7FFFFFFFu ? 0x7FFFFFFF : static_cast<int>(timeout_ms);
    const int r = ::poll(&p, 1, wait);
    if (r < 0 && errno != EINTR) return fail(core::status::io_error, "poll", errno);
    if (r <= 0) return std::size_t{0};
  }
  std::size_t got = 0;
  while (!rx.full()) {
    can_frame k{};
    const ssize_t n = ::recv(fd_, &k, sizeof k, MSG_DONTWAIT);
    if (n < 0) {
      const int err = errno;
      if (err == EINTR) continue;
      if (err == EAGAIN || err == EWOULDBLOCK) break;
      if (err == ENETDOWN || err == ENODEV || err == ENXIO) {
        ++down_events_;
        if (got > 0) break;  // report the frames now, the error is not repeated
        return fail(core::status::bus_error, "interface went down", err);
      }
      return fail(core::status::io_error, "recv", err);
    }
    if (n != static_cast<ssize_t>(sizeof k)) continue;  // not a classic frame (CAN FD is off)
    if ((k.can_id & CAN_RTR_FLAG) != 0 && (k.can_id & CAN_ERR_FLAG) == 0) continue;  // rprime uses no RTR
    if (!kernel_filters_ && user_count_ > 0 && !user_accepts(k.can_id)) continue;
    hal::can_frame f{};
    f.error = (k.can_id & CAN_ERR_FLAG) != 0;
    f.extended = !f.error && (k.can_id & CAN_EFF_FLAG) != 0;
    f.id = f.error ? (k.can_id & CAN_ERR_MASK) : (k.can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK));
    f.dlc = k.len > 8 ? 8 : k.len;
    std::memcpy(f.data, k.data, f.dlc);
    if (f.error && (f.id & CAN_ERR_BUSOFF) != 0) ++bus_off_;
    rx.push(f);
    ++got;
  }
  return got;
}

}  // namespace rprime::can
