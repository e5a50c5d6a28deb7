#include "teleop/can/socketcan_bus.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "teleop/core/error.hpp"
#include "teleop/core/time.hpp"

namespace teleop::can {

bool socketcan_available(const std::string& interface) {
  if (interface.empty() || interface.size() >= IFNAMSIZ) return false;
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) return false;  // no AF_CAN in this kernel
  ::close(fd);
  return if_nametoindex(interface.c_str()) != 0;
}

SocketCanBus::SocketCanBus(const std::string& interface, const std::vector<IdRange>& accept)
    : interface_(interface) {
  if (interface.empty() || interface.size() >= IFNAMSIZ) {
    throw ResourceError("SocketCAN: invalid interface name '" + interface + "'");
  }
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) {
    throw ResourceError("SocketCAN: cannot open a CAN_RAW socket (" +
                        std::string(std::strerror(errno)) +
                        "): this kernel has no AF_CAN; use can.interface: udp");
  }
  const auto fail = [&](const std::string& what) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    throw ResourceError("SocketCAN " + interface + ": " + what + ": " + std::strerror(err));
  };
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, interface.c_str(), IFNAMSIZ - 1);
  if (::ioctl(fd_, SIOCGIFINDEX, &ifr) < 0) fail("no such interface");

  std::vector<can_filter> filters;
  for (const IdRange& r : accept) {
    for (std::uint32_t id = r.first; id <= r.last; ++id) {
      filters.push_back(can_filter{id, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG});
    }
  }
  if (!filters.empty() &&
      ::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                   static_cast<socklen_t>(filters.size() * sizeof(can_filter))) < 0) {
    fail("CAN_RAW_FILTER");
  }
  const can_err_mask_t err_mask = kErrorClasses;
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) < 0) {
    fail("CAN_RAW_ERR_FILTER");
  }
  const int on = 1;
  if (::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) < 0) fail("SO_TIMESTAMPNS");

  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) < 0) fail("bind");
}

SocketCanBus::~SocketCanBus() {
  if (fd_ >= 0) ::close(fd_);
}

SendStatus SocketCanBus::send(const Frame& frame) {
  if (frame.is_error() || frame.id > CAN_SFF_MASK || frame.dlc > 8) return SendStatus::kError;
  can_frame out{};
  out.can_id = frame.id;
  out.can_dlc = frame.dlc;
  std::memcpy(out.data, frame.data.data(), frame.dlc);
  // The TX queue is short (txqueuelen 10): wait for room a few times, 1 ms at most each.
  constexpr int kRetries = 3;
  for (int attempt = 0; attempt <= kRetries; ++attempt) {
    const ssize_t n = ::write(fd_, &out, sizeof out);
    if (n == static_cast<ssize_t>(sizeof out)) {
      ++sent_;
      return SendStatus::kSent;
    }
    if (n < 0 && (errno == ENOBUFS || errno == EAGAIN || errno == EINTR)) {
      pollfd pfd{fd_, POLLOUT, 0};
      ::poll(&pfd, 1, 1);
      continue;
    }
    return SendStatus::kError;  // ENETDOWN (interface down), EIO, ...
  }
  ++dropped_;
  return SendStatus::kDropped;
}

std::optional<Frame> SocketCanBus::receive(int timeout_ms) {
  pollfd pfd{fd_, POLLIN, 0};
  if (::poll(&pfd, 1, timeout_ms) <= 0) return std::nullopt;
  can_frame in{};
  iovec iov{&in, sizeof in};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))] = {};
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(fd_, &msg, 0);
  if (n < 0) return std::nullopt;
  if (n != static_cast<ssize_t>(sizeof in) || in.can_dlc > 8) {  // CAN FD or truncated
    ++malformed_;
    return std::nullopt;
  }
  Frame frame;
  frame.stamp_ns = realtime_ns();
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      frame.stamp_ns = static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
    }
  }
  std::memcpy(frame.data.data(), in.data, 8);
  frame.dlc = in.can_dlc;
  if ((in.can_id & CAN_ERR_FLAG) != 0) {
    frame.error_class = in.can_id & CAN_ERR_MASK;
    ++error_frames_;
    return frame;
  }
  if ((in.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG)) != 0) {  // not of this protocol
    ++malformed_;
    return std::nullopt;
  }
  frame.id = in.can_id & CAN_SFF_MASK;
  return frame;
}

std::string SocketCanBus::describe() const { return "SocketCAN " + interface_; }

BusCounters SocketCanBus::counters() const {
  return {sent_.load(), dropped_.load(), malformed_.load(), error_frames_.load()};
}

}  // namespace teleop::can
