#include "teleop/gloves/udp_glove.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <cstring>
#include <utility>

#include "teleop/core/error.hpp"
#include "teleop/core/format.hpp"

namespace teleop::gloves {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the glove datagram is little-endian; this build assumes a little-endian host");

template <typename T>
T load(std::span<const std::uint8_t> b, std::size_t at) {
  T v;
  std::memcpy(&v, b.data() + at, sizeof v);
  return v;
}

template <typename T>
void store(std::vector<std::uint8_t>& b, T v) {
  const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
  b.insert(b.end(), p, p + sizeof v);
}


}  // namespace

DatagramDecode decode_datagram(std::span<const std::uint8_t> b) {
  DatagramDecode r;
  if (b.size() < kDatagramHeader) {
    r.problem = "short: " + std::to_string(b.size()) + " bytes, the header alone is 24";
    return r;
  }
  if (std::memcmp(b.data(), "TGLV", 4) != 0) {
    r.problem = "no \"TGLV\" at its start: not a glove datagram";
    return r;
  }
  if (b[4] != kDatagramVersion) {
    r.problem = "version " + std::to_string(b[4]) + ", this receiver reads version 1";
    return r;
  }
  GloveDatagram d;
  std::size_t expected = 0;
  if (b[5] == 0) {
    d.model = DatagramModel::kCyberGloveRaw22;
    expected = 22;
  } else if (b[5] == 1) {
    d.model = DatagramModel::kJointAngles20;
    expected = 20;
  } else if (b[5] == 2) {
    d.model = DatagramModel::kCyberGloveRaw18;
    expected = 18;
  } else {
    r.problem = "model " + std::to_string(b[5]) +
                " (expected 0: CyberGlove raw 22, 1: joint angles 20, 2: CyberGlove raw 18)";
    return r;
  }
  const std::size_t count = load<std::uint16_t>(b, 6);
  if (count != expected) {
    r.problem = "count " + std::to_string(count) + " for model " + std::to_string(b[5]) +
                " (expected " + std::to_string(expected) + ")";
    return r;
  }
  if (b.size() != kDatagramHeader + 8 * count) {
    r.problem = std::to_string(b.size()) + " bytes for " + std::to_string(count) +
                " values (expected " + std::to_string(kDatagramHeader + 8 * count) + ")";
    return r;
  }
  d.seq = load<std::uint64_t>(b, 8);
  d.stamp_ns = load<std::int64_t>(b, 16);
  if (d.stamp_ns < 0) {
    r.problem = "stamp_ns " + std::to_string(d.stamp_ns) + " (expected ns since 1970, or 0)";
    return r;
  }
  d.values.resize(count);
  for (std::size_t i = 0; i < count; ++i) d.values[i] = load<double>(b, kDatagramHeader + 8 * i);
  // The glove model's own check, the one every glove source makes (glove_model.hpp).
  r.problem = check_glove_values(kind_of(d.model), d.values);
  if (!r.problem.empty()) return r;
  r.datagram = std::move(d);
  return r;
}

std::vector<std::uint8_t> encode_datagram(const GloveDatagram& d) {
  std::vector<std::uint8_t> b{'T', 'G', 'L', 'V', kDatagramVersion,
                              static_cast<std::uint8_t>(d.model)};
  store<std::uint16_t>(b, static_cast<std::uint16_t>(d.values.size()));
  store<std::uint64_t>(b, d.seq);
  store<std::int64_t>(b, d.stamp_ns);
  for (const double v : d.values) store<double>(b, v);
  return b;
}

DatagramReceiver::DatagramReceiver(std::int64_t silence_ns, std::int64_t takeover_ns)
    : silence_ns_(silence_ns), gate_(takeover_ns) {}

DatagramReceiver::Outcome DatagramReceiver::dropped(Drop kind, std::uint64_t& counter,
                                                    std::string why, std::int64_t mono_ns) {
  ++counter;
  Outcome o;
  o.drop = kind;
  o.why = std::move(why);
  if (!drop_logged_ || mono_ns - last_drop_log_ns_ >= 1'000'000'000) {
    o.log_drop = true;
    drop_logged_ = true;
    last_drop_log_ns_ = mono_ns;
  }
  return o;
}

DatagramReceiver::Outcome DatagramReceiver::offer(std::span<const std::uint8_t> bytes,
                                                  const std::string& from, bool truncated,
                                                  std::int64_t mono_ns, std::int64_t realtime_ns) {
  ++counters_.received;
  if (truncated) {
    return dropped(Drop::kMalformed, counters_.malformed,
                   "from " + from + ": longer than any glove datagram", mono_ns);
  }
  DatagramDecode d = decode_datagram(bytes);
  if (!d.datagram) {
    return dropped(Drop::kMalformed, counters_.malformed, "from " + from + ": " + d.problem,
                   mono_ns);
  }
  std::int64_t origin = realtime_ns;
  if (d.datagram->stamp_ns != 0) {
    const std::int64_t off = d.datagram->stamp_ns - realtime_ns;
    if (off > kStampAheadNs || off < -kStampBehindNs) {
      return dropped(Drop::kClockOff, counters_.clock_off,
                     "from " + from + ": stamp_ns is " +
                         std::to_string(static_cast<double>(off) * 1e-9) +
                         " s from this machine's clock (send 0 to let teleop-glove stamp)",
                     mono_ns);
    }
    origin = d.datagram->stamp_ns;
  }
  switch (gate_.offer(from, d.datagram->seq, mono_ns)) {
    case DatagramGate::Verdict::kOutOfOrder:
      return dropped(Drop::kOutOfOrder, counters_.out_of_order,
                     "from " + from + ": seq " + std::to_string(d.datagram->seq) +
                         " is not after the last one published",
                     mono_ns);
    case DatagramGate::Verdict::kOtherSender:
      return dropped(Drop::kOtherSender, counters_.other_sender,
                     "from " + from + ": another sender than " + gate_.sender() +
                         ", which is followed",
                     mono_ns);
    case DatagramGate::Verdict::kAccept:
      break;
  }
  Outcome o;
  if (gate_.take_restart() || last_accepted_ns_ == 0) {
    o.note = "following the glove datagrams of " + gate_.sender() + " from seq " +
             std::to_string(d.datagram->seq);
  } else if (silent_) {
    o.note = "glove datagrams from " + gate_.sender() + " again: publishing";
  }
  silent_ = false;
  last_accepted_ns_ = mono_ns;
  o.kind = kind_of(d.datagram->model);
  o.values = std::move(d.datagram->values);
  o.origin_ns = origin;
  return o;
}

std::optional<std::string> DatagramReceiver::quiet(std::int64_t mono_ns) {
  if (last_accepted_ns_ == 0 || silent_ || mono_ns - last_accepted_ns_ < silence_ns_) {
    return std::nullopt;
  }
  silent_ = true;
  return "no glove datagram from " + gate_.sender() + " for " +
         format_double(static_cast<double>(silence_ns_) * 1e-9) +
         " s: publishing nothing until one comes";
}

DatagramGate::Verdict DatagramGate::offer(const std::string& from, std::uint64_t seq,
                                          std::int64_t now_ns) {
  const bool silent = !sender_.empty() && now_ns - last_ns_ >= takeover_ns_;
  if (sender_.empty() || (silent && from != sender_)) {
    restarted_ = !sender_.empty();
    sender_ = from;
  } else if (from != sender_) {
    return Verdict::kOtherSender;
  } else if (seq <= last_seq_) {
    if (!silent) return Verdict::kOutOfOrder;
    restarted_ = true;  // the same sender, counting afresh after a silence
  }
  last_seq_ = seq;
  last_ns_ = now_ns;
  return Verdict::kAccept;
}

bool is_ipv4_address(const std::string& address) {
  in_addr a{};
  return ::inet_pton(AF_INET, address.c_str(), &a) == 1;
}

UdpGloveSocket::UdpGloveSocket(const std::string& address, int port) {
  const std::string where = address + ":" + std::to_string(port);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  if (port < 0 || port > 65535 || ::inet_pton(AF_INET, address.c_str(), &a.sin_addr) != 1) {
    throw ResourceError(where + ": expected an IPv4 address and a port 0..65535");
  }
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd_ < 0) throw ResourceError(where + ": cannot make a UDP socket: " + std::strerror(errno));
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd_);
    fd_ = -1;
    throw ResourceError(where + ": cannot listen for glove datagrams: " + why);
  }
  socklen_t len = sizeof a;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
}

UdpGloveSocket::~UdpGloveSocket() {
  if (fd_ >= 0) ::close(fd_);
}

std::optional<UdpGloveSocket::Received> UdpGloveSocket::receive(int timeout_ms) {
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, timeout_ms) <= 0) return std::nullopt;
  // One byte more than the longest glove datagram: a longer one shows as truncated.
  std::uint8_t buf[kDatagramHeader + 8 * 32 + 1];
  sockaddr_in from{};
  socklen_t len = sizeof from;
  const ssize_t n = ::recvfrom(fd_, buf, sizeof buf, MSG_TRUNC,
                               reinterpret_cast<sockaddr*>(&from), &len);
  if (n < 0) return std::nullopt;
  Received r;
  r.truncated = static_cast<std::size_t>(n) > sizeof buf - 1;
  r.bytes.assign(buf, buf + std::min<std::size_t>(static_cast<std::size_t>(n), sizeof buf));
  char addr[INET_ADDRSTRLEN] = "?";
  ::inet_ntop(AF_INET, &from.sin_addr, addr, sizeof addr);
  r.from = std::string(addr) + ":" + std::to_string(ntohs(from.sin_port));
  return r;
}

}  // namespace teleop::gloves
