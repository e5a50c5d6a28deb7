// UdpLoopbackBus: CAN frames as UDP datagrams on 127.0.0.1.

#include "teleop/can/udp_loopback_bus.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "teleop/core/error.hpp"
#include "teleop/core/time.hpp"

namespace teleop::can {
namespace {

constexpr int kTimeoutMs = 2000;  // generous: loopback delivers in microseconds

/// Two buses wired to each other, on a port pair in 49000-49999 picked from the pid so that
/// concurrently running test processes do not clash; a busy pair is skipped.
struct BusPair {
  std::uint16_t a_port = 0;
  std::uint16_t b_port = 0;
  std::unique_ptr<UdpLoopbackBus> a;
  std::unique_ptr<UdpLoopbackBus> b;
};

BusPair open_pair() {
  constexpr int kPairs = 500;
  const int start = static_cast<int>(::getpid() % kPairs);
  for (int i = 0; i < kPairs; ++i) {
    BusPair p;
    p.a_port = static_cast<std::uint16_t>(49000 + 2 * ((start + i) % kPairs));
    p.b_port = static_cast<std::uint16_t>(p.a_port + 1);
    try {
      p.a = std::make_unique<UdpLoopbackBus>(p.a_port, p.b_port);
      p.b = std::make_unique<UdpLoopbackBus>(p.b_port, p.a_port);
      return p;
    } catch (const ResourceError&) {
      // this pair is taken; try the next one
    }
  }
  return {};
}

/// A plain UDP socket, to send datagrams the bus would never send itself.
class RawUdpSocket {
 public:
  RawUdpSocket() : fd_(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0)) {}
  RawUdpSocket(const RawUdpSocket&) = delete;
  RawUdpSocket& operator=(const RawUdpSocket&) = delete;
  ~RawUdpSocket() {
    if (fd_ >= 0) ::close(fd_);
  }
  bool ok() const { return fd_ >= 0; }

  bool send_to(std::uint16_t port, const std::vector<std::uint8_t>& bytes) const {
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(port);
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const ssize_t n = ::sendto(fd_, bytes.data(), bytes.size(), 0,
                               reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
    return n == static_cast<ssize_t>(bytes.size());
  }

 private:
  int fd_;
};

/// The 16-byte datagram layout of udp_loopback_bus.hpp.
std::vector<std::uint8_t> datagram(std::uint32_t id, std::uint8_t dlc) {
  std::vector<std::uint8_t> bytes(kUdpFrameSize, 0);
  for (std::size_t i = 0; i < 4; ++i) bytes[i] = static_cast<std::uint8_t>(id >> (8 * i));
  bytes[4] = dlc;
  return bytes;
}

Frame sample_frame() {
  Frame f;
  f.id = 0x123;
  f.dlc = 5;
  f.data = {1, 2, 3, 4, 5, 0, 0, 0};
  return f;
}

class UdpLoopbackBusTest : public ::testing::Test {
 protected:
  void SetUp() override {
    pair_ = open_pair();
    if (!pair_.a) GTEST_SKIP() << "no free UDP port pair on 127.0.0.1 in 49000-49999";
  }

  /// Sends a good frame from a to b and expects it to be the next frame b returns.
  void expect_good_frame_passes() {
    ASSERT_EQ(pair_.a->send(sample_frame()), SendStatus::kSent);
    const std::optional<Frame> got = pair_.b->receive(kTimeoutMs);
    ASSERT_TRUE(got.has_value());
    EXPECT_EQ(got->id, 0x123u);
  }

  BusPair pair_;
};

TEST_F(UdpLoopbackBusTest, DeliversAFrameFromOneBusToTheOther) {
  const std::int64_t before = realtime_ns();
  ASSERT_EQ(pair_.a->send(sample_frame()), SendStatus::kSent);
  const std::optional<Frame> got = pair_.b->receive(kTimeoutMs);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->id, 0x123u);
  EXPECT_EQ(got->dlc, 5);
  EXPECT_EQ(got->data, sample_frame().data);
  EXPECT_GE(got->stamp_ns, before);
  EXPECT_EQ(pair_.b->malformed(), 0u);
}

TEST_F(UdpLoopbackBusTest, DeliversFramesInBothDirections) {
  Frame f = sample_frame();
  f.id = 0x7FF;
  f.dlc = 8;
  f.data = {0xFF, 0xEE, 0xDD, 0xCC, 0xBB, 0xAA, 0x99, 0x88};
  ASSERT_EQ(pair_.b->send(f), SendStatus::kSent);
  const std::optional<Frame> got = pair_.a->receive(kTimeoutMs);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->id, 0x7FFu);
  EXPECT_EQ(got->dlc, 8);
  EXPECT_EQ(got->data, f.data);
}

TEST_F(UdpLoopbackBusTest, CountsADatagramOfTheWrongSizeAsMalformedAndDoesNotReturnIt) {
  const RawUdpSocket raw;
  ASSERT_TRUE(raw.ok());
  ASSERT_TRUE(raw.send_to(pair_.b_port, std::vector<std::uint8_t>(10, 0x01)));
  EXPECT_FALSE(pair_.b->receive(kTimeoutMs).has_value());
  EXPECT_EQ(pair_.b->malformed(), 1u);

  std::vector<std::uint8_t> too_long = datagram(0x123, 5);
  too_long.push_back(0);
  ASSERT_TRUE(raw.send_to(pair_.b_port, too_long));
  EXPECT_FALSE(pair_.b->receive(kTimeoutMs).has_value());
  EXPECT_EQ(pair_.b->malformed(), 2u);

  expect_good_frame_passes();
  EXPECT_EQ(pair_.b->malformed(), 2u);
}

TEST_F(UdpLoopbackBusTest, CountsAnEmptyDatagramAsMalformed) {
  const RawUdpSocket raw;
  ASSERT_TRUE(raw.ok());
  ASSERT_TRUE(raw.send_to(pair_.b_port, {}));
  EXPECT_FALSE(pair_.b->receive(kTimeoutMs).has_value());
  EXPECT_EQ(pair_.b->malformed(), 1u);
}

TEST_F(UdpLoopbackBusTest, CountsADlcAboveEightAsMalformed) {
  const RawUdpSocket raw;
  ASSERT_TRUE(raw.ok());
  ASSERT_TRUE(raw.send_to(pair_.b_port, datagram(0x123, 9)));
  EXPECT_FALSE(pair_.b->receive(kTimeoutMs).has_value());
  EXPECT_EQ(pair_.b->malformed(), 1u);
  expect_good_frame_passes();
}

TEST_F(UdpLoopbackBusTest, CountsAnIdBeyondElevenBitsAsMalformed) {
  const RawUdpSocket raw;
  ASSERT_TRUE(raw.ok());
  ASSERT_TRUE(raw.send_to(pair_.b_port, datagram(0x800, 8)));
  EXPECT_FALSE(pair_.b->receive(kTimeoutMs).has_value());
  EXPECT_EQ(pair_.b->malformed(), 1u);
  expect_good_frame_passes();
}

TEST_F(UdpLoopbackBusTest, AcceptsAWellFormedDatagramFromAnySender) {
  const RawUdpSocket raw;
  ASSERT_TRUE(raw.ok());
  std::vector<std::uint8_t> bytes = datagram(0x701, 1);
  bytes[8] = 0x05;
  ASSERT_TRUE(raw.send_to(pair_.b_port, bytes));
  const std::optional<Frame> got = pair_.b->receive(kTimeoutMs);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->id, 0x701u);
  EXPECT_EQ(got->dlc, 1);
  EXPECT_EQ(got->data[0], 0x05);
}

TEST_F(UdpLoopbackBusTest, ReturnsNothingWhenNoFrameArrivesInTime) {
  EXPECT_FALSE(pair_.b->receive(10).has_value());
  EXPECT_EQ(pair_.b->malformed(), 0u);
}

TEST_F(UdpLoopbackBusTest, RefusesAPortThatIsAlreadyBound) {
  try {
    const UdpLoopbackBus clash(pair_.a_port, pair_.b_port);
    FAIL() << "binding 127.0.0.1:" << pair_.a_port << " twice did not throw";
  } catch (const ResourceError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot bind 127.0.0.1:" + std::to_string(pair_.a_port)),
              std::string::npos)
        << e.what();
  }
}

TEST_F(UdpLoopbackBusTest, SaysItIsASimulationAndNamesItsPorts) {
  const std::string d = pair_.a->describe();
  EXPECT_NE(d.find("simulated"), std::string::npos) << d;
  EXPECT_NE(d.find(std::to_string(pair_.a_port) + " -> " + std::to_string(pair_.b_port)),
            std::string::npos)
      << d;
}

}  // namespace
}  // namespace teleop::can

namespace teleop::can {
namespace {

TEST(UdpLoopbackBusFilters, DeliversOnlyAcceptedIdsButEveryErrorFrame) {
  const auto base = static_cast<std::uint16_t>(49500 + (getpid() % 200) * 2);
  UdpLoopbackBus host(base, static_cast<std::uint16_t>(base + 1), {{0x180, 0x183}});
  UdpLoopbackBus hand(static_cast<std::uint16_t>(base + 1), base);
  Frame unwanted;
  unwanted.id = 0x100;
  unwanted.dlc = 1;
  Frame wanted;
  wanted.id = 0x181;
  wanted.dlc = 1;
  Frame err;
  err.error_class = CAN_ERR_BUSOFF;
  ASSERT_EQ(hand.send(unwanted), SendStatus::kSent);
  ASSERT_EQ(hand.send(wanted), SendStatus::kSent);
  ASSERT_EQ(hand.send(err), SendStatus::kSent);
  std::vector<Frame> got;
  for (int i = 0; i < 5; ++i) {
    if (auto f = host.receive(50)) got.push_back(*f);
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].id, 0x181u);
  EXPECT_TRUE(got[1].is_bus_off());
  EXPECT_EQ(host.counters().error_frames, 1u);
}

}  // namespace
}  // namespace teleop::can
