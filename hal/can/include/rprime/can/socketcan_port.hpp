// hal::can_port over a Linux SocketCAN raw socket (library rprime_socketcan,
// Linux only). This header includes no OS header; socketcan_port_linux.cpp
// is the only file in rprime that includes <linux/can.h> or the socket
// headers.
//
// The socket is non-blocking, bound to one interface, has kernel filters
// for the ids the owner receives, and receives every CAN error frame
// (reported as can_frame::error with the error-class bits in `id`, see
// messages.hpp error_class). Own frames are not received back; other
// sockets on the same host (candump) see them. Not thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rprime/can/message_set.hpp"
#include "rprime/core/ring.hpp"
#include "rprime/core/status.hpp"
#include "rprime/hal/can_port.hpp"

namespace rprime::can {

// hal::can_port over a Linux SocketCAN raw socket (non-blocking). Linux only.
class socketcan_port final : public hal::can_port {
 public:
  static constexpr std::size_t max_filters = 16;  // most receive filters open() takes
  static constexpr std::size_t message_capacity = 128;  // bytes of error_message()

  socketcan_port() = default;
  ~socketcan_port() override;
  socketcan_port(const socketcan_port&) = delete;
  socketcan_port& operator=(const socketcan_port&) = delete;

  // Opens `ifname` (e.g. "vcan0", "can0") receiving only the standard ids
  // in ids[0..count) (count 0: every standard and extended frame), plus
  // error frames. Closes a previously open socket first.
  // Returns: ok; invalid_argument (empty or > 15 character name, count >
  // max_filters); unsupported when the kernel has no CAN ("vcan0: this kernel has
  // no CAN support ..."); not_found for a missing interface ("vcan0: no
  // such CAN interface") or one that is not CAN; io_error otherwise.
  // Every message starts with the interface name.
  // error_message() says which, in words.
  core::status open(const char* ifname, const std::uint32_t* ids, std::size_t count);

  // open() with filters for every message of the set that `receiver`
  // receives (those the other node sends).
  core::status open_as(node receiver, const char* ifname);

  // Closes the socket (idempotent). send/poll then return io_error.
  void close();

  // true while a socket is open.
  [[nodiscard]] bool is_open() const { return fd_ >= 0; }
  // What the last failing call did, e.g. "vcan0: no such CAN interface";
  // "" after a success. Valid until the next call on this port.
  [[nodiscard]] const char* error_message() const { return message_; }
  // The interface given to open(), "" if none.
  [[nodiscard]] const char* interface_name() const { return name_; }
  // The socket, for callers that multiplex it in poll()/select(); -1 closed.
  [[nodiscard]] int native_handle() const { return fd_; }

  // Error frames received with the bus-off class bit, and receive errors
  // (ENETDOWN: the interface went down) since open().
  [[nodiscard]] std::uint32_t bus_off_frames() const { return bus_off_; }
  [[nodiscard]] std::uint32_t down_events() const { return down_events_; }  // ENETDOWN receive errors
  // false when the socket layer refused the receive filters with
  // ENOPROTOOPT (qemu-user 7.2 does not translate SOL_CAN_RAW options):
  // open() then succeeds, filters the ids in user space and gets no error
  // frames (bus_off_frames() stays 0).
  [[nodiscard]] bool kernel_filters() const { return kernel_filters_; }

 private:
  core::status do_send(const hal::can_frame& f) override;
  core::result<std::size_t> do_poll(core::ring<hal::can_frame>& rx, hal::millis timeout_ms) override;
  core::status fail(core::status s, const char* what, int err);
  bool user_accepts(std::uint32_t can_id) const;  // the user-space filter of !kernel_filters_

  int fd_ = -1;
  bool kernel_filters_ = true;
  std::uint32_t user_ids_[max_filters]{};  // the ids kept when !kernel_filters_
  std::size_t user_count_ = 0;
  std::uint32_t bus_off_ = 0;
  std::uint32_t down_events_ = 0;
  char name_[16]{};
  char message_[message_capacity]{};
};

}  // namespace rprime::can
