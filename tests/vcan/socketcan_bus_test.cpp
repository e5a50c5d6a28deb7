// SocketCanBus on a real kernel CAN stack. Needs a vcan0 (or TELEOP_TEST_CAN_DEVICE)
// interface: ctest runs it only inside the QEMU VM of tests/vcan (label vcan); run alone on
// a machine without the interface it fails, loudly, rather than pass.

#include <gtest/gtest.h>
#include <linux/can.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

#include "teleop/can/bus_config.hpp"
#include "teleop/can/codec.hpp"
#include "teleop/can/socketcan_bus.hpp"
#include "teleop/core/error.hpp"
#include "teleop/core/time.hpp"

namespace teleop::can {
namespace {

std::string device() {
  const char* d = std::getenv("TELEOP_TEST_CAN_DEVICE");
  return d != nullptr ? d : "vcan0";
}

class SocketCan : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(socketcan_available(device()))
        << device() << " is not available: run this test through tests/vcan (ctest -L vcan)";
  }
};

TEST_F(SocketCan, HostAndHandEndsExchangeFramesWithKernelTimestamps) {
  SocketCanBus host(device(), accepted_ids(BusEnd::kHost));
  SocketCanBus hand(device(), accepted_ids(BusEnd::kHand));
  std::vector<Frame> frames;
  const std::vector<double> joints(13, 0.25);
  ASSERT_EQ(encode_joints(kCommandBaseId, 3, joints, frames), EncodeStatus::kOk);
  const std::int64_t before = realtime_ns();
  for (const Frame& f : frames) ASSERT_EQ(host.send(f), SendStatus::kSent);
  SegmentAssembler assembler(kCommandBaseId, 13);
  FeedStatus last = FeedStatus::kIncomplete;
  for (int i = 0; i < 10 && last != FeedStatus::kComplete; ++i) {
    const auto f = hand.receive(100);
    ASSERT_TRUE(f.has_value()) << "frame " << i << " never arrived";
    EXPECT_GE(f->stamp_ns, before);
    EXPECT_LT(f->stamp_ns - before, kNsPerS);
    last = assembler.feed(*f);
  }
  ASSERT_EQ(last, FeedStatus::kComplete);
  EXPECT_EQ(assembler.seq(), 3);
  for (double v : assembler.vector()) EXPECT_NEAR(v, 0.25, 1e-4);
  EXPECT_EQ(host.counters().sent, frames.size());
}

TEST_F(SocketCan, FiltersLetOnlyTheOtherEndsIdsThrough) {
  SocketCanBus host(device(), accepted_ids(BusEnd::kHost));
  SocketCanBus hand(device(), accepted_ids(BusEnd::kHand));
  Frame own;  // a command frame: the host end must not hear its own kind of traffic
  own.id = kCommandBaseId;
  own.dlc = 1;
  Frame foreign;  // an id of no one in the protocol
  foreign.id = 0x555;
  foreign.dlc = 1;
  Frame state;
  state.id = kStateBaseId;
  state.dlc = 1;
  ASSERT_EQ(hand.send(own), SendStatus::kSent);
  ASSERT_EQ(hand.send(foreign), SendStatus::kSent);
  ASSERT_EQ(hand.send(state), SendStatus::kSent);
  const auto got = host.receive(200);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->id, kStateBaseId);
  EXPECT_FALSE(host.receive(100).has_value()) << "a filtered frame came through";
}

TEST_F(SocketCan, ErrorFramesCannotBeSentAndExtendedFramesAreNotOurs) {
  SocketCanBus host(device(), accepted_ids(BusEnd::kHost));
  Frame err;
  err.error_class = CAN_ERR_BUSOFF;
  EXPECT_EQ(host.send(err), SendStatus::kError);
  // An extended-id frame on the bus, from another node: never delivered as protocol data.
  const int raw = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  ASSERT_GE(raw, 0);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(if_nametoindex(device().c_str()));
  ASSERT_EQ(::bind(raw, reinterpret_cast<const sockaddr*>(&addr), sizeof addr), 0);
  can_frame ext{};
  ext.can_id = (kStateBaseId | CAN_EFF_FLAG);
  ext.can_dlc = 1;
  ASSERT_EQ(::write(raw, &ext, sizeof ext), static_cast<ssize_t>(sizeof ext));
  ::close(raw);
  EXPECT_FALSE(host.receive(100).has_value());
}

TEST_F(SocketCan, AMissingInterfaceIsNamed) {
  try {
    SocketCanBus bus("teleopnone0", {});
    FAIL() << "opened a missing interface";
  } catch (const ResourceError& e) {
    EXPECT_NE(std::string(e.what()).find("teleopnone0: no such interface"), std::string::npos)
        << e.what();
  }
}

TEST_F(SocketCan, AutoPicksSocketCanWhenTheDeviceExists) {
  BusConfig c;
  c.device = device();
  const auto bus = open_bus(c, BusEnd::kHost, 0);
  EXPECT_EQ(bus->describe(), "SocketCAN " + device());
}

}  // namespace
}  // namespace teleop::can
