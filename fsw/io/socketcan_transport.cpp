#include "io/socketcan_transport.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace fsw::io {

const char* to_string(OpenStatus s) {
  switch (s) {
    case OpenStatus::kOk: return "ok";
    case OpenStatus::kNoCanSupport: return "kernel has no SocketCAN (socket(PF_CAN) failed)";
    case OpenStatus::kNoInterface: return "no such CAN interface";
    case OpenStatus::kNameTooLong: return "interface name too long";
    case OpenStatus::kBindFailed: return "bind failed";
    case OpenStatus::kSocketOptionFailed: return "setsockopt failed";
  }
  return "unknown";
}

bool socketcan_supported() {
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    return false;
  }
  ::close(fd);
  return true;
}

SocketCanTransport::~SocketCanTransport() { close(); }

void SocketCanTransport::close() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

OpenStatus SocketCanTransport::open(const char* ifname, bool receive_own) {
  close();
  const std::size_t len = ::strnlen(ifname, IFNAMSIZ);
  if (len == 0 || len >= IFNAMSIZ) {
    return OpenStatus::kNameTooLong;
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    return OpenStatus::kNoCanSupport;
  }
  const unsigned int index = ::if_nametoindex(ifname);
  if (index == 0) {
    ::close(fd);
    return OpenStatus::kNoInterface;
  }
  const int own = receive_own ? 1 : 0;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof(own)) != 0) {
    ::close(fd);
    return OpenStatus::kSocketOptionFailed;
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  // NOLINTNEXTLINE: the sockets API takes the generic address type.
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) {
    ::close(fd);
    return OpenStatus::kBindFailed;
  }
  fd_ = fd;
  return OpenStatus::kOk;
}

TxStatus SocketCanTransport::send(const CanFrame& frame) {
  if (fd_ < 0) {
    ++counters_.tx_error;
    return TxStatus::kClosed;
  }
  if (!frame_is_sendable(frame)) {
    ++counters_.tx_invalid;
    return TxStatus::kInvalidFrame;
  }
  can_frame raw{};
  raw.can_id = frame.extended ? ((frame.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (frame.id & CAN_SFF_MASK);
  if (frame.remote) {
    raw.can_id |= CAN_RTR_FLAG;
  }
  raw.can_dlc = frame.dlc;
  std::memcpy(raw.data, frame.data.data(), frame.data.size());
  const ssize_t n = ::write(fd_, &raw, sizeof(raw));
  if (n == static_cast<ssize_t>(sizeof(raw))) {
    ++counters_.tx_ok;
    return TxStatus::kOk;
  }
  if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS)) {
    ++counters_.tx_busy;
    return TxStatus::kBusy;
  }
  ++counters_.tx_error;
  return TxStatus::kError;
}

RxStatus SocketCanTransport::receive(CanFrame* frame, std::int64_t timeout_us) {
  if (fd_ < 0) {
    ++counters_.rx_error;
    return RxStatus::kClosed;
  }
  can_frame raw{};
  ssize_t n = ::read(fd_, &raw, sizeof(raw));
  if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK) && timeout_us > 0) {
    pollfd p{fd_, POLLIN, 0};
    const std::int64_t ms = (timeout_us + 999) / 1000;
    const int pr = ::poll(&p, 1, static_cast<int>(ms > 60000 ? 60000 : ms));
    if (pr == 0) {
      return RxStatus::kTimeout;
    }
    if (pr < 0) {
      ++counters_.rx_error;
      return RxStatus::kError;
    }
    n = ::read(fd_, &raw, sizeof(raw));
  }
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK) {
      return RxStatus::kTimeout;
    }
    ++counters_.rx_error;
    return RxStatus::kError;
  }
  if (n != static_cast<ssize_t>(sizeof(raw)) || raw.can_dlc > 8) {
    ++counters_.rx_dropped;
    return RxStatus::kDropped;
  }
  CanFrame f{};
  f.extended = (raw.can_id & CAN_EFF_FLAG) != 0;
  f.remote = (raw.can_id & CAN_RTR_FLAG) != 0;
  f.error = (raw.can_id & CAN_ERR_FLAG) != 0;
  f.id = f.extended ? (raw.can_id & CAN_EFF_MASK) : (raw.can_id & CAN_SFF_MASK);
  f.dlc = raw.can_dlc;
  std::memcpy(f.data.data(), raw.data, f.data.size());
  *frame = f;
  ++counters_.rx_ok;
  return RxStatus::kFrame;
}

}  // namespace fsw::io
