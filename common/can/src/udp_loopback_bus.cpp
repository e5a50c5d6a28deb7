#include "teleop/can/udp_loopback_bus.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <linux/can.h>

#include "teleop/core/error.hpp"
#include "teleop/core/time.hpp"

namespace teleop::can {
namespace {
sockaddr_in loopback(std::uint16_t port) {
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return addr;
}
}  // namespace

UdpLoopbackBus::UdpLoopbackBus(std::uint16_t local_port, std::uint16_t peer_port,
                               std::vector<IdRange> accept)
    : local_port_(local_port), peer_port_(peer_port), accept_(std::move(accept)) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw ResourceError(std::string("UDP CAN bus: socket: ") + std::strerror(errno));
  const sockaddr_in addr = loopback(local_port);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int err = errno;
    ::close(fd_);
    throw ResourceError("UDP CAN bus: cannot bind 127.0.0.1:" + std::to_string(local_port) +
                        ": " + std::strerror(err));
  }
}

UdpLoopbackBus::~UdpLoopbackBus() { ::close(fd_); }

SendStatus UdpLoopbackBus::send(const Frame& frame) {
  std::uint8_t buf[kUdpFrameSize] = {};
  const std::uint32_t id = frame.is_error() ? frame.error_class : frame.id;
  for (int i = 0; i < 4; ++i) buf[i] = static_cast<std::uint8_t>(id >> (8 * i));
  buf[4] = frame.dlc;
  buf[5] = frame.is_error() ? 1 : 0;
  std::memcpy(buf + 8, frame.data.data(), 8);
  const sockaddr_in peer = loopback(peer_port_);
  constexpr int kRetries = 3;
  for (int attempt = 0; attempt <= kRetries; ++attempt) {
    const ssize_t n = ::sendto(fd_, buf, sizeof buf, 0, reinterpret_cast<const sockaddr*>(&peer),
                               sizeof peer);
    if (n == static_cast<ssize_t>(sizeof buf)) {
      ++sent_;
      return SendStatus::kSent;
    }
    if (n < 0 && errno == ECONNREFUSED) {  // nobody listening yet
      ++dropped_;
      return SendStatus::kDropped;
    }
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != ENOBUFS &&
        errno != EINTR) {
      return SendStatus::kError;
    }
  }
  ++dropped_;
  return SendStatus::kDropped;
}

std::optional<Frame> UdpLoopbackBus::receive(int timeout_ms) {
  pollfd pfd{fd_, POLLIN, 0};
  if (::poll(&pfd, 1, timeout_ms) <= 0) return std::nullopt;
  std::uint8_t buf[kUdpFrameSize + 1] = {};
  const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
  if (n < 0) return std::nullopt;
  if (n != static_cast<ssize_t>(kUdpFrameSize) || buf[4] > 8 || buf[5] > 1 || buf[6] != 0 ||
      buf[7] != 0) {
    ++malformed_;
    return std::nullopt;
  }
  Frame frame;
  const std::uint32_t id = static_cast<std::uint32_t>(buf[0]) |
                           static_cast<std::uint32_t>(buf[1]) << 8 |
                           static_cast<std::uint32_t>(buf[2]) << 16 |
                           static_cast<std::uint32_t>(buf[3]) << 24;
  if (buf[5] == 1) {
    if (id == 0 || (id & ~CAN_ERR_MASK) != 0) {
      ++malformed_;
      return std::nullopt;
    }
    frame.error_class = id;
    ++error_frames_;
  } else {
    if (id > 0x7FF) {
      ++malformed_;
      return std::nullopt;
    }
    if (!accepted(id)) return std::nullopt;
    frame.id = id;
  }
  frame.dlc = buf[4];
  std::memcpy(frame.data.data(), buf + 8, 8);
  frame.stamp_ns = realtime_ns();
  return frame;
}

bool UdpLoopbackBus::accepted(std::uint32_t id) const {
  if (accept_.empty()) return true;
  for (const IdRange& r : accept_) {
    if (id >= r.first && id <= r.last) return true;
  }
  return false;
}

BusCounters UdpLoopbackBus::counters() const {
  return {sent_.load(), dropped_.load(), malformed_.load(), error_frames_.load()};
}

std::string UdpLoopbackBus::describe() const {
  return "simulated CAN over UDP loopback (127.0.0.1:" + std::to_string(local_port_) + " -> " +
         std::to_string(peer_port_) + ")";
}

}  // namespace teleop::can
