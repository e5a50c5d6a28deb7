// The glove datagram (teleop::gloves, docs/glove-udp.md): its checks, the order and sender
// gate, and a real socket on loopback.

#include "teleop/gloves/udp_glove.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "teleop/core/error.hpp"

namespace teleop::gloves {
namespace {

using Bytes = std::vector<std::uint8_t>;

GloveDatagram angles(std::uint64_t seq) {
  GloveDatagram d;
  d.model = DatagramModel::kJointAngles20;
  d.seq = seq;
  d.stamp_ns = 1'700'000'000'000'000'000;
  for (int i = 0; i < 20; ++i) d.values.push_back(0.05 * i);
  return d;
}

TEST(Datagram, TheHeaderIsLaidOutAsDocumented) {
  const Bytes b = encode_datagram(angles(7));
  ASSERT_EQ(b.size(), 24u + 8 * 20);
  EXPECT_EQ(std::memcmp(b.data(), "TGLV", 4), 0);
  EXPECT_EQ(b[4], 1);   // version
  EXPECT_EQ(b[5], 1);   // model: joint angles
  EXPECT_EQ(b[6], 20);  // count, little-endian
  EXPECT_EQ(b[7], 0);
  EXPECT_EQ(b[8], 7);  // seq, little-endian
  double v1 = 0;
  std::memcpy(&v1, b.data() + 24 + 8, 8);
  EXPECT_EQ(v1, 0.05);
}

TEST(Datagram, DecodesWhatWasEncoded) {
  const DatagramDecode d = decode_datagram(encode_datagram(angles(42)));
  ASSERT_TRUE(d.datagram.has_value()) << d.problem;
  EXPECT_EQ(d.datagram->seq, 42u);
  EXPECT_EQ(d.datagram->stamp_ns, 1'700'000'000'000'000'000);
  EXPECT_EQ(d.datagram->values, angles(42).values);
}

TEST(Datagram, RefusesEachMalformedDatagramSayingWhatIsWrong) {
  const Bytes good = encode_datagram(angles(1));
  const auto problem = [](Bytes b) { return decode_datagram(b).problem; };
  EXPECT_NE(problem(Bytes(good.begin(), good.begin() + 10)).find("short: 10 bytes"), std::string::npos);
  Bytes magic = good;
  magic[0] = 'X';
  EXPECT_NE(problem(magic).find("TGLV"), std::string::npos);
  Bytes version = good;
  version[4] = 2;
  EXPECT_NE(problem(version).find("version 2"), std::string::npos);
  Bytes model = good;
  model[5] = 9;
  EXPECT_NE(problem(model).find("model 9"), std::string::npos);
  Bytes count = good;
  count[6] = 21;
  EXPECT_NE(problem(count).find("count 21"), std::string::npos);
  EXPECT_NE(problem(Bytes(good.begin(), good.end() - 8)).find("176 bytes for 20 values"), std::string::npos);
  Bytes longer = good;
  longer.push_back(0);
  EXPECT_FALSE(decode_datagram(longer).datagram.has_value());
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity(), 7.0}) {
    GloveDatagram d = angles(1);
    d.values[3] = bad;
    EXPECT_NE(problem(encode_datagram(d)).find("value 3 is"), std::string::npos) << bad;
  }
  GloveDatagram stamp = angles(1);
  stamp.stamp_ns = -5;
  EXPECT_NE(problem(encode_datagram(stamp)).find("stamp_ns -5"), std::string::npos);
}

TEST(Datagram, RawCountsAre1To255AsTheGloveSendsThem) {
  GloveDatagram d;
  d.model = DatagramModel::kCyberGloveRaw22;
  d.values.assign(22, 128.0);
  EXPECT_TRUE(decode_datagram(encode_datagram(d)).datagram.has_value());
  d.values[8] = -1.0;  // no marker: a glove without a sensor sends model 2
  EXPECT_NE(decode_datagram(encode_datagram(d)).problem.find("value 8 is -1"), std::string::npos);
  d.values[8] = -0.5;
  EXPECT_NE(decode_datagram(encode_datagram(d)).problem.find("value 8 is"), std::string::npos);
  d.values[8] = 256.0;
  EXPECT_FALSE(decode_datagram(encode_datagram(d)).datagram.has_value());
  // A CyberGlove's sensor byte is never 0 (docs/cyberglove.md): 0 and the subnormal numbers
  // just above it are no count a glove sends.
  d.values[8] = 0.0;
  EXPECT_NE(decode_datagram(encode_datagram(d)).problem.find("value 8 is 0 (expected a raw count 1..255"),
            std::string::npos);
  d.values[8] = std::numeric_limits<double>::denorm_min();
  EXPECT_NE(decode_datagram(encode_datagram(d)).problem.find("value 8 is 4.94"), std::string::npos);
  d.values[8] = 1.0;
  EXPECT_TRUE(decode_datagram(encode_datagram(d)).datagram.has_value());
}

TEST(Datagram, AGloveWithoutDipSensorsSendsModel2With18Counts) {
  GloveDatagram d;
  d.model = DatagramModel::kCyberGloveRaw18;
  d.values.assign(18, 90.0);
  const DatagramDecode ok = decode_datagram(encode_datagram(d));
  ASSERT_TRUE(ok.datagram.has_value()) << ok.problem;
  EXPECT_EQ(kind_of(ok.datagram->model), GloveKind::kCyberGloveRaw18);
  EXPECT_EQ(ok.datagram->values.size(), 18u);
  d.values.assign(22, 90.0);
  EXPECT_EQ(decode_datagram(encode_datagram(d)).problem, "count 22 for model 2 (expected 18)");
  std::vector<std::uint8_t> b = encode_datagram(d);
  b[5] = 3;
  EXPECT_EQ(decode_datagram(b).problem,
            "model 3 (expected 0: CyberGlove raw 22, 1: joint angles 20, 2: CyberGlove raw 18)");
}

constexpr std::int64_t kS = 1'000'000'000;
constexpr std::int64_t kRt = 1'800'000'000 * kS;  // CLOCK_REALTIME "now" of these tests

std::vector<std::uint8_t> angles(std::uint64_t seq, std::int64_t stamp_ns) {
  GloveDatagram d;
  d.model = DatagramModel::kJointAngles20;
  d.seq = seq;
  d.stamp_ns = stamp_ns;
  d.values.assign(20, 0.25);
  return encode_datagram(d);
}

TEST(DatagramReceiver, TakesAStampWithin1sAheadAnd10sBehindAndOtherwiseDropsIt) {
  DatagramReceiver r(kS);
  const auto o = r.offer(angles(1, kRt + kS), "h:1", false, 10, kRt);
  ASSERT_TRUE(o.kind.has_value()) << o.why;
  EXPECT_EQ(o.origin_ns, kRt + kS);
  EXPECT_EQ(o.note, "following the glove datagrams of h:1 from seq 1");
  EXPECT_EQ(r.offer(angles(2, kRt - 10 * kS), "h:1", false, 20, kRt).origin_ns, kRt - 10 * kS);
  const auto ahead = r.offer(angles(3, kRt + kS + 1), "h:1", false, 30, kRt);
  EXPECT_FALSE(ahead.kind);
  EXPECT_EQ(ahead.drop, DatagramReceiver::Drop::kClockOff);
  EXPECT_EQ(ahead.why.rfind("from h:1: stamp_ns is 1.0", 0), 0u) << ahead.why;
  EXPECT_FALSE(r.offer(angles(4, kRt - 10 * kS - 1), "h:1", false, 40, kRt).kind);
  // 0: the receiver stamps it now.
  EXPECT_EQ(r.offer(angles(5, 0), "h:1", false, 50, kRt).origin_ns, kRt);
  EXPECT_EQ(r.counters().clock_off, 2u);
  EXPECT_EQ(r.counters().received, 5u);
}

TEST(DatagramReceiver, ReportsASilenceOnceWhenItStartsAndOnceWhenDatagramsComeAgain) {
  DatagramReceiver r(kS);
  EXPECT_FALSE(r.quiet(5 * kS)) << "no silence before the first datagram";
  ASSERT_TRUE(r.offer(angles(1, 0), "h:1", false, 10 * kS, kRt).kind);
  EXPECT_FALSE(r.quiet(11 * kS - 1));
  EXPECT_EQ(r.quiet(11 * kS), "no glove datagram from h:1 for 1 s: publishing nothing until one comes");
  EXPECT_FALSE(r.quiet(12 * kS)) << "reported twice";
  // The same sender's count going on: published again, and said once.
  EXPECT_EQ(r.offer(angles(2, 0), "h:1", false, 12 * kS, kRt).note,
            "glove datagrams from h:1 again: publishing");
  EXPECT_FALSE(r.quiet(12 * kS + 1));
  EXPECT_TRUE(r.offer(angles(3, 0), "h:1", false, 12 * kS + 2, kRt).note.empty());
}

TEST(DatagramReceiver, DropsAndCountsEachKindAndLogsAtMostOneDropASecond) {
  DatagramReceiver r(kS);
  ASSERT_TRUE(r.offer(angles(5, 0), "h:1", false, 0, kRt).kind);
  const auto dup = r.offer(angles(5, 0), "h:1", false, 1, kRt);
  EXPECT_EQ(dup.drop, DatagramReceiver::Drop::kOutOfOrder);
  EXPECT_TRUE(dup.log_drop);
  const auto other = r.offer(angles(6, 0), "h:2", false, 2, kRt);
  EXPECT_EQ(other.drop, DatagramReceiver::Drop::kOtherSender);
  EXPECT_FALSE(other.log_drop) << "a second drop logged within the second";
  const auto cut = r.offer(angles(7, 0), "h:1", true, 3, kRt);
  EXPECT_EQ(cut.why, "from h:1: longer than any glove datagram");
  const std::vector<std::uint8_t> junk{'x', 'y'};
  const auto bad = r.offer(junk, "h:1", false, kS + 1, kRt);
  EXPECT_EQ(bad.drop, DatagramReceiver::Drop::kMalformed);
  EXPECT_TRUE(bad.log_drop) << "a second later a drop is logged again";
  EXPECT_EQ(r.counters().malformed, 2u);
  EXPECT_EQ(r.counters().out_of_order, 1u);
  EXPECT_EQ(r.counters().other_sender, 1u);
}

TEST(DatagramGate, DropsOutOfOrderAndDuplicatesAndOtherSenders) {
  DatagramGate g(1'000'000'000);
  using V = DatagramGate::Verdict;
  EXPECT_EQ(g.offer("a:1", 5, 0), V::kAccept);
  EXPECT_EQ(g.offer("a:1", 6, 10), V::kAccept);
  EXPECT_EQ(g.offer("a:1", 6, 20), V::kOutOfOrder);  // duplicate
  EXPECT_EQ(g.offer("a:1", 4, 30), V::kOutOfOrder);  // late
  EXPECT_EQ(g.offer("b:2", 100, 40), V::kOtherSender);
  EXPECT_EQ(g.offer("a:1", 9, 50), V::kAccept);  // a gap is fine: lost datagrams
  EXPECT_FALSE(g.take_restart());
}

TEST(DatagramGate, AfterASilenceASenderMayCountAfreshOrAnotherMayTakeOver) {
  DatagramGate g(1'000'000'000);
  using V = DatagramGate::Verdict;
  EXPECT_EQ(g.offer("a:1", 500, 0), V::kAccept);
  EXPECT_EQ(g.offer("a:1", 0, 999'999'999), V::kOutOfOrder);  // not silent long enough
  EXPECT_EQ(g.offer("a:1", 0, 1'100'000'000), V::kAccept);   // the SDK restarted
  EXPECT_TRUE(g.take_restart());
  EXPECT_FALSE(g.take_restart());
  EXPECT_EQ(g.offer("b:2", 3, 2'200'000'000), V::kAccept);  // a's silent: b takes over
  EXPECT_EQ(g.sender(), "b:2");
  EXPECT_TRUE(g.take_restart());
  EXPECT_EQ(g.offer("a:1", 1, 2'300'000'000), V::kOtherSender);
}

TEST(UdpGloveSocket, ReceivesADatagramOnLoopbackWithItsSender) {
  UdpGloveSocket sock("127.0.0.1", 0);
  ASSERT_GT(sock.port(), 0);
  const int tx = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(tx, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(sock.port()));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const Bytes b = encode_datagram(angles(3));
  ASSERT_EQ(::sendto(tx, b.data(), b.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to),
            static_cast<ssize_t>(b.size()));
  Bytes huge(1000, 1);
  ASSERT_GT(::sendto(tx, huge.data(), huge.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to), 0);
  ::close(tx);
  const auto r = sock.receive(1000);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->bytes, b);
  EXPECT_FALSE(r->truncated);
  EXPECT_EQ(r->from.rfind("127.0.0.1:", 0), 0u) << r->from;
  const auto big = sock.receive(1000);
  ASSERT_TRUE(big.has_value());
  EXPECT_TRUE(big->truncated);
  EXPECT_FALSE(sock.receive(50).has_value());
}

TEST(UdpGloveSocket, RefusesABadAddressAndAPortInUseNamingThem) {
  EXPECT_THROW(UdpGloveSocket("not-an-address", 5000), ResourceError);
  UdpGloveSocket a("127.0.0.1", 0);
  try {
    UdpGloveSocket b("127.0.0.1", a.port());
    FAIL() << "a second socket bound the same port";
  } catch (const ResourceError& e) {
    EXPECT_NE(std::string(e.what()).find(std::to_string(a.port())), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace teleop::gloves
