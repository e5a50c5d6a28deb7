// open_bus: which transport a BusConfig opens, and on which ports.

#include "teleop/can/bus_config.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "teleop/can/socketcan_bus.hpp"
#include "teleop/can/udp_loopback_bus.hpp"
#include "teleop/core/error.hpp"

namespace teleop::can {
namespace {

/// A host port in 49000-49998 picked from the pid, so concurrent test processes do not clash.
int pid_host_port(int attempt) {
  return 49000 + 2 * static_cast<int>((::getpid() + attempt) % 500);
}

TEST(OpenBus, RefusesAnUnknownInterface) {
  BusConfig c;
  c.interface = "serial";
  try {
    (void)open_bus(c, BusEnd::kHost, 0);
    FAIL() << "open_bus accepted interface 'serial'";
  } catch (const ResourceError& e) {
    EXPECT_NE(std::string(e.what()).find("'serial'"), std::string::npos) << e.what();
  }
}

TEST(OpenBus, SocketCanOnAMissingInterfaceNamesIt) {
  BusConfig c;
  c.interface = "socketcan";
  c.device = "teleopnone0";
  try {
    (void)open_bus(c, BusEnd::kHost, 0);
    FAIL() << "opened a SocketCAN interface that does not exist";
  } catch (const ResourceError& e) {
    // Without AF_CAN the socket fails first; with it, the interface lookup does.
    const std::string what = e.what();
    EXPECT_TRUE(what.find("no AF_CAN") != std::string::npos ||
                what.find("teleopnone0: no such interface") != std::string::npos)
        << what;
  }
}

TEST(OpenBus, AutoFallsBackToUdpWhenTheDefaultDeviceIsMissing) {
  BusConfig c;
  if (socketcan_available(c.device)) GTEST_SKIP() << c.device << " exists on this machine";
  c.host_port = 49990;
  const auto bus = open_bus(c, BusEnd::kHost, 0);
  EXPECT_NE(bus->describe().find("simulated CAN over UDP"), std::string::npos) << bus->describe();
}

TEST(OpenBus, AutoRefusesANamedDeviceThatIsMissing) {
  BusConfig c;
  c.device = "teleopnone0";
  c.host_port = 49990;
  try {
    (void)open_bus(c, BusEnd::kHost, 0);
    FAIL() << "fell back to the UDP bus for a device that was named";
  } catch (const ResourceError& e) {
    EXPECT_NE(std::string(e.what()).find("can.device: SocketCAN interface 'teleopnone0' does not "
                                         "exist"),
              std::string::npos)
        << e.what();
  }
}

TEST(OpenBus, ConnectsTheHostEndToTheHandEndOnAdjacentPorts) {
  for (int attempt = 0; attempt < 20; ++attempt) {
    BusConfig c;
    c.host_port = pid_host_port(attempt);
    std::unique_ptr<Bus> host;
    std::unique_ptr<Bus> hand;
    try {
      host = open_bus(c, BusEnd::kHost, 0);
      hand = open_bus(c, BusEnd::kHand, 0);
    } catch (const ResourceError&) {
      continue;  // the pair is taken by another process; try the next one
    }
    EXPECT_NE(host->describe().find(std::to_string(c.host_port) + " -> " +
                                    std::to_string(c.host_port + 1)),
              std::string::npos)
        << host->describe();
    Frame f;
    f.id = 0x100;
    f.dlc = 2;
    f.data[0] = 0x42;
    ASSERT_EQ(host->send(f), SendStatus::kSent);
    const std::optional<Frame> at_hand = hand->receive(2000);
    ASSERT_TRUE(at_hand.has_value());
    EXPECT_EQ(at_hand->data[0], 0x42);
    f.id = 0x180;
    ASSERT_EQ(hand->send(f), SendStatus::kSent);
    const std::optional<Frame> at_host = host->receive(2000);
    ASSERT_TRUE(at_host.has_value());
    EXPECT_EQ(at_host->id, 0x180u);
    return;
  }
  GTEST_SKIP() << "no free UDP port pair on 127.0.0.1 in 49000-49999";
}

TEST(OpenBus, DerivesTheHostPortFromTheDdsDomainWhenHostPortIsZero) {
  const BusConfig c;  // host_port 0
  ASSERT_EQ(c.host_port, 0);
  const int domain = 150 + static_cast<int>(::getpid() % 80);  // ports 6300-6459
  std::unique_ptr<Bus> host;
  try {
    host = open_bus(c, BusEnd::kHost, domain);
  } catch (const ResourceError& e) {
    GTEST_SKIP() << "port for DDS domain " << domain << " is taken: " << e.what();
  }
  const int port = 6000 + 2 * domain;  // kUdpBasePort
  EXPECT_NE(host->describe().find(std::to_string(port) + " -> " + std::to_string(port + 1)),
            std::string::npos)
      << host->describe();
  EXPECT_THROW(UdpLoopbackBus(static_cast<std::uint16_t>(port), 1), ResourceError)
      << "the host end should hold 127.0.0.1:" << port;
}

}  // namespace
}  // namespace teleop::can
