#pragma once
// The glove datagram: how a glove that only has a vendor SDK (Manus and others) reaches
// teleop-glove. The SDK's sample program sends one UDP datagram a sample (docs/glove-udp.md
// has the format and a sender in a few lines of Python); teleop-glove --source udp checks
// each and publishes it on teleop/glove. Little-endian, 24 bytes of header, then the values:
//
//   offset  size  field
//        0     4  magic "TGLV"
//        4     1  version: 1
//        5     1  model: 0 CyberGlove raw counts (22 values, 1..255), 1 joint angles (20
//                 values, rad, |v| <= 2 pi), 2 CyberGlove raw counts without the four DIP
//                 sensors (18 values, 1..255): the values are checked by the model's
//                 check_glove_values (glove_model.hpp)
//        6     2  count: the number of values (22, 20 or 18, as the model says)
//        8     8  seq: the sender's sample counter, +1 a sample
//       16     8  stamp_ns: when the SDK read the glove (CLOCK_REALTIME, ns), or 0: unknown
//       24  8*count  values, IEEE 754 doubles
//
// decode_datagram is pure; DatagramGate keeps order and one sender; UdpGloveSocket is the
// socket.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "teleop/gloves/glove_model.hpp"

namespace teleop::gloves {

inline constexpr std::uint8_t kDatagramVersion = 1;
inline constexpr std::size_t kDatagramHeader = 24;

enum class DatagramModel : std::uint8_t {
  kCyberGloveRaw22 = 0,
  kJointAngles20 = 1,
  kCyberGloveRaw18 = 2,
};

/// The glove model a datagram's model byte names (the same numbers).
constexpr GloveKind kind_of(DatagramModel m) { return static_cast<GloveKind>(m); }

struct GloveDatagram {
  DatagramModel model = DatagramModel::kJointAngles20;
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;
  std::vector<double> values;
};

/// A datagram or why it is not one ("short: 12 bytes, the header alone is 24", "value 3 is
/// nan", ...).
struct DatagramDecode {
  std::optional<GloveDatagram> datagram;
  std::string problem;
};
DatagramDecode decode_datagram(std::span<const std::uint8_t> bytes);
/// The bytes of a datagram (the tests' and the benchmark's sender).
std::vector<std::uint8_t> encode_datagram(const GloveDatagram& d);

/// Keeps the published stream in order and from one sender:
///  - a seq not above the last one accepted is out of order (or a duplicate): dropped;
///  - a datagram from another address than the sender's is dropped, until the sender has
///    been silent for `takeover_ns` (the SDK restarted on another port, or moved): then the
///    newcomer is the sender, and its seq starts afresh;
///  - after `takeover_ns` of silence the same sender may also start its seq afresh (an SDK
///    restart counts from 0 again).
class DatagramGate {
 public:
  explicit DatagramGate(std::int64_t takeover_ns = 1'000'000'000) : takeover_ns_(takeover_ns) {}
  enum class Verdict { kAccept, kOutOfOrder, kOtherSender };
  Verdict offer(const std::string& from, std::uint64_t seq, std::int64_t now_ns);
  /// The address of the sender followed, empty before the first datagram.
  const std::string& sender() const { return sender_; }
  /// True once when the sender changed or restarted its count (for a log line).
  bool take_restart() { return std::exchange(restarted_, false); }

 private:
  std::int64_t takeover_ns_;
  std::string sender_;
  std::uint64_t last_seq_ = 0;
  std::int64_t last_ns_ = 0;
  bool restarted_ = false;
};

/// teleop-glove's datagram source without its socket and clock: each datagram received is
/// decoded, its stamp checked against this machine's clock, passed through the DatagramGate,
/// and published or dropped and counted; the sender's silence is reported once when it starts
/// and once when datagrams come again; a drop is logged at most once a second. Time is passed
/// in (CLOCK_MONOTONIC for silence and logging, CLOCK_REALTIME for the stamp window), so every
/// rule is tested without waiting. Not thread-safe.
class DatagramReceiver {
 public:
  /// `silence_ns`: no accepted datagram for this long is a silence; `takeover_ns`: the gate's.
  explicit DatagramReceiver(std::int64_t silence_ns, std::int64_t takeover_ns = 1'000'000'000);

  /// A sender's stamp is the sample's origin when it lies in this window around this
  /// machine's clock: another clock would make every latency figure a lie.
  static constexpr std::int64_t kStampAheadNs = 1'000'000'000;   // at most 1 s ahead
  static constexpr std::int64_t kStampBehindNs = 10'000'000'000; // at most 10 s behind

  enum class Drop { kNone, kMalformed, kClockOff, kOutOfOrder, kOtherSender };
  struct Outcome {
    /// The sample to publish (its model, values and origin stamp, CLOCK_REALTIME ns), or none.
    std::optional<GloveKind> kind;
    std::vector<double> values;
    std::int64_t origin_ns = 0;
    Drop drop = Drop::kNone;
    std::string why;          // a drop's reason, "from ADDRESS:PORT: ..."
    bool log_drop = false;    // the first drop in a second: log `why`
    std::string note;         // a change to log once ("following ...", "... again"), or empty
  };
  /// One datagram from `from` (truncated: cut by the socket), received at `mono_ns`.
  Outcome offer(std::span<const std::uint8_t> bytes, const std::string& from, bool truncated,
                std::int64_t mono_ns, std::int64_t realtime_ns);
  /// Nothing received by `mono_ns`: the line to log when a silence starts (once), else none.
  std::optional<std::string> quiet(std::int64_t mono_ns);

  struct Counters {
    std::uint64_t received = 0, malformed = 0, clock_off = 0, out_of_order = 0, other_sender = 0;
  };
  const Counters& counters() const { return counters_; }
  const std::string& sender() const { return gate_.sender(); }

 private:
  Outcome dropped(Drop kind, std::uint64_t& counter, std::string why, std::int64_t mono_ns);

  std::int64_t silence_ns_;
  DatagramGate gate_;
  Counters counters_;
  std::int64_t last_accepted_ns_ = 0;  // 0: none yet
  std::int64_t last_drop_log_ns_ = 0;
  bool drop_logged_ = false;
  bool silent_ = false;
};

/// True for a dotted IPv4 address (what UdpGloveSocket binds to).
bool is_ipv4_address(const std::string& address);

/// A UDP socket bound to address:port (127.0.0.1 by default in teleop-glove: a sender on
/// another machine must be allowed on purpose, --bind 0.0.0.0, since whatever reaches the
/// port drives the hand).
class UdpGloveSocket {
 public:
  /// @throws ResourceError naming the address, port and reason (in use, bad address).
  UdpGloveSocket(const std::string& address, int port);
  ~UdpGloveSocket();
  UdpGloveSocket(const UdpGloveSocket&) = delete;
  UdpGloveSocket& operator=(const UdpGloveSocket&) = delete;
  struct Received {
    std::vector<std::uint8_t> bytes;
    std::string from;  // "ADDRESS:PORT"
    bool truncated = false;  // longer than any glove datagram: cut
  };
  /// Waits at most timeout_ms for one datagram.
  std::optional<Received> receive(int timeout_ms);
  /// The port bound (the one asked for, or the kernel's choice for port 0).
  int port() const { return port_; }

 private:
  int fd_ = -1;
  int port_ = 0;
};

}  // namespace teleop::gloves
