// DynamixelHand against the SIMULATED chain served on a real pseudo-terminal (PtyChain): the
// hand opens the pty as it would /dev/ttyUSB0 and speaks Protocol 2.0 to it. The chain records
// what a driver must never do (a goal or torque before the position was read, a goal outside
// the limits, a jump), and each such check is first shown to fire on a deliberately wrong
// client, so that a pass means something. Tests wait for conditions with a deadline.

#include <gtest/gtest.h>

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "teleop/core/error.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dynamixel/dynamixel_hand.hpp"
#include "teleop/dynamixel/pty_chain.hpp"

namespace {

using namespace teleop;
using namespace teleop::dynamixel;
using hardware::Health;
using hardware::WriteStatus;

constexpr std::uint16_t kXc330M288 = 1240;
constexpr std::uint16_t kXm430W350 = 1020;

// The ADAPT profile (12 motors, 0..1): motor value v is 1000 + 2000 v ticks.
hand::HandProfile profile() { return hand::adapt_profile(); }

std::vector<SimServoSpec> chain_specs(std::size_t n, std::int32_t first_position = 1500) {
  std::vector<SimServoSpec> specs;
  for (std::size_t i = 0; i < n; ++i) {
    SimServoSpec s;
    s.id = static_cast<std::uint8_t>(i + 1);
    s.model = kXc330M288;
    s.position_ticks = first_position + static_cast<std::int32_t>(i) * 37;
    s.min_position_ticks = 1000;
    s.max_position_ticks = 3000;
    specs.push_back(s);
  }
  return specs;
}

DynamixelConfig config_for(const std::string& device, std::size_t n) {
  DynamixelConfig c;
  c.device = device;
  c.baud = 4000000;
  c.reply_timeout_ms = 50;  // a loaded machine: the pty server may be scheduled late
  c.retries = 2;
  c.fault_after_cycles = 2;
  c.reconnect_interval_ms = 20;
  c.model = "XC330-M288";
  for (std::size_t i = 0; i < n; ++i) {
    DynamixelJoint j;
    j.id = static_cast<int>(i + 1);
    j.zero_ticks = 1000;
    j.ticks_per_unit = 2000;
    j.min_ticks = 1000;
    j.max_ticks = 3000;
    c.joints.push_back(j);
  }
  return c;
}

struct Sink : hardware::HandMeasurementSink {
  std::vector<hardware::HandMeasurement> got;
  void on_measurement(const hardware::HandMeasurement& m, std::int64_t) override { got.push_back(m); }
};

// Cycles the hand until `done` (checked after each cycle) or 10 s.
bool cycle_until(DynamixelHand& hand, Sink& sink, const std::function<bool()>& done) {
  const std::int64_t deadline = monotonic_ns() + 10'000'000'000;
  while (monotonic_ns() < deadline) {
    hand.cycle(monotonic_ns(), std::chrono::microseconds(1000), sink);
    if (done()) return true;
    sleep_until_monotonic(monotonic_ns() + 2'000'000);
  }
  return false;
}

SimViolations violations(PtyChain& pty) {
  SimViolations v;
  pty.with_chain([&](SimulatedChain& c) { v = c.violations(); });
  return v;
}

SimulatedChain::ServoState servo(PtyChain& pty, std::uint8_t id) {
  SimulatedChain::ServoState s;
  pty.with_chain([&](SimulatedChain& c) { s = *c.servo(id); });
  return s;
}

std::string activate_error(const std::vector<SimServoSpec>& specs, std::size_t configured) {
  PtyChain pty{SimulatedChain(specs)};
  DynamixelHand hand(profile(), config_for(pty.device(), configured));
  try {
    hand.activate(monotonic_ns());
  } catch (const ResourceError& e) {
    return e.what();
  }
  return "";
}

TEST(DynamixelHand, RefusesAChainThatLacksAConfiguredIdNamingIt) {
  std::vector<SimServoSpec> specs = chain_specs(12);
  specs.erase(specs.begin() + 6);  // id 7 absent
  const std::string e = activate_error(specs, 12);
  EXPECT_NE(e.find("no servo answers a ping at id(s) 7;"), std::string::npos) << e;
}

TEST(DynamixelHand, RefusesAServoOfAnotherModelNamingItsIdAndModel) {
  std::vector<SimServoSpec> specs = chain_specs(12);
  specs[4].model = kXm430W350;  // id 5
  const std::string e = activate_error(specs, 12);
  EXPECT_NE(e.find("id 5 is XM430-W350 (1020), expected XC330-M288 (1240)"), std::string::npos) << e;
}

TEST(DynamixelHand, RefusesAServoAnsweringAPingUnderAnotherIdNamingBoth) {
  PtyChain pty{SimulatedChain(chain_specs(12))};
  pty.with_chain([](SimulatedChain& c) { c.set_answer_as(5, 9); });
  DynamixelHand hand(profile(), config_for(pty.device(), 12));
  try {
    hand.activate(monotonic_ns());
    FAIL() << "activated a chain where id 5 answers as 9";
  } catch (const ResourceError& e) {
    EXPECT_NE(std::string(e.what()).find("a ping of id 5 is answered by id 9;"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(violations(pty).torque_before_read, 0u);
}

TEST(DynamixelHand, WritesTheCurrentLimitInTheModelsUnitsToCurrentLimitAndGoalCurrent) {
  // An XM430's current unit is 2.69 mA: 269 mA is 100 units; an XC330's is 1 mA.
  for (const auto& [name, model, expected] :
       {std::tuple{"XM430-W350", kXm430W350, 100u}, std::tuple{"XC330-M288", kXc330M288, 269u}}) {
    // Plain copies: clang 14 cannot capture structured bindings in a lambda.
    const std::string model_name = name;
    const std::uint32_t units = expected;
    std::vector<SimServoSpec> specs = chain_specs(12);
    for (SimServoSpec& s : specs) s.model = model;
    PtyChain pty{SimulatedChain(specs)};
    DynamixelConfig c = config_for(pty.device(), 12);
    c.model = model_name;
    for (DynamixelJoint& j : c.joints) j.current_limit_ma = 269;
    DynamixelHand hand(profile(), c);
    hand.activate(monotonic_ns());
    pty.with_chain([&](SimulatedChain& ch) {
      for (std::uint8_t id = 1; id <= 12; ++id) {
        EXPECT_EQ(ch.register_value(id, xseries::kCurrentLimit), units)
            << model_name << " id " << int(id);
        EXPECT_EQ(ch.register_value(id, xseries::kGoalCurrent), units)
            << model_name << " id " << int(id);
        EXPECT_EQ(ch.register_value(id, xseries::kOperatingMode),
                  xseries::kModeCurrentBasedPosition);
      }
    });
  }
}

TEST(DynamixelHand, ReopeningAnUnpoweredChainIsRetriedAndThenResynchronises) {
  PtyChain pty{SimulatedChain(chain_specs(12)), ::testing::TempDir() + "dxl-unpowered-link"};
  DynamixelHand hand(profile(), config_for(pty.device(), 12));
  hand.activate(monotonic_ns());
  Sink sink;
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kOk; }));
  pty.unplug();
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kFault; }));
  // The adapter is back, the servos' power is not: every servo silent.
  pty.with_chain([](SimulatedChain& c) {
    for (std::uint8_t id = 1; id <= 12; ++id) c.set_silent(id, true);
  });
  pty.replug();
  ASSERT_TRUE(cycle_until(hand, sink, [&] {
    return hand.health(0).reason.find("id 1 does not answer a ping") != std::string::npos;
  })) << hand.health(0).reason;
  EXPECT_EQ(hand.health(0).health, Health::kFault);
  pty.with_chain([](SimulatedChain& c) {
    for (std::uint8_t id = 1; id <= 12; ++id) c.set_silent(id, false);
    c.power_cycle(0);
  });
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kOk; }));
  EXPECT_EQ(hand.stats().reconnects, 1u);
  EXPECT_EQ(violations(pty).goal_before_read, 0u);
  EXPECT_EQ(violations(pty).torque_before_read, 0u);
}

TEST(DynamixelHand, RefusesADeviceThatDoesNotOpenNamingIt) {
  DynamixelHand hand(profile(), config_for("/nonexistent/ttyUSB9", 12));
  try {
    hand.activate(0);
    FAIL() << "activated on a missing device";
  } catch (const ResourceError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ttyUSB9"), std::string::npos) << e.what();
  }
}

TEST(DynamixelHand, TheChainCatchesAGoalOrTorqueBeforeThePositionWasRead) {
  // The negative control: a client that writes a goal and enables torque straight away.
  PtyChain pty{SimulatedChain(chain_specs(2))};
  SerialPort port;
  port.open(pty.device(), 4000000);
  DynamixelBus bus(port, {std::chrono::microseconds(50000), 2});
  Bytes goal;
  put_u32(goal, 2000);
  ASSERT_TRUE(bus.write(1, xseries::kGoalPosition.address, goal).ok());
  const std::uint8_t on = 1;
  ASSERT_TRUE(bus.write(1, xseries::kTorqueEnable.address, std::span<const std::uint8_t>(&on, 1)).ok());
  EXPECT_EQ(violations(pty).goal_before_read, 1u);
  EXPECT_EQ(violations(pty).torque_before_read, 1u);
}

TEST(DynamixelHand, ReadsEveryPositionBeforeAnyGoalAndAcceptsNoGoalBeforeTheMeasuredPose) {
  PtyChain pty{SimulatedChain(chain_specs(12))};
  DynamixelHand hand(profile(), config_for(pty.device(), 12));
  hand.activate(monotonic_ns());
  EXPECT_EQ(hand.health(0).health, Health::kStarting);
  const std::vector<double> open(12, 0.2);
  EXPECT_EQ(hand.write(open, {1, 0}, monotonic_ns()), WriteStatus::kNotReady);

  Sink sink;
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return !sink.got.empty(); }));
  EXPECT_EQ(hand.health(0).health, Health::kOk);
  // The measured pose is the chain's, servo by servo (1500 + 37 i ticks).
  for (std::size_t j = 0; j < 12; ++j) {
    EXPECT_NEAR(sink.got.front().joints[j], (500.0 + 37.0 * static_cast<double>(j)) / 2000.0, 1e-3) << j;
    EXPECT_TRUE(servo(pty, static_cast<std::uint8_t>(j + 1)).torque);
  }
  const SimViolations v = violations(pty);
  EXPECT_EQ(v.goal_before_read, 0u);
  EXPECT_EQ(v.torque_before_read, 0u);
  EXPECT_LE(v.max_goal_step_ticks, 1);  // torque on at the measured pose: nothing moved

  ASSERT_EQ(hand.write(open, {2, 0}, monotonic_ns()), WriteStatus::kAccepted);
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return servo(pty, 12).goal_ticks == 1400; }));
  EXPECT_TRUE(cycle_until(hand, sink, [&] {
    return std::abs(sink.got.back().joints[11] - 0.2) < 0.01;  // the lag and speed limit let it arrive
  }));
  ASSERT_TRUE(sink.got.back().applied.has_value() || sink.got.size() > 1);
}

TEST(DynamixelHand, TheChainCatchesAGoalOutsideItsLimits) {
  PtyChain pty{SimulatedChain(chain_specs(1))};
  SerialPort port;
  port.open(pty.device(), 4000000);
  DynamixelBus bus(port, {std::chrono::microseconds(50000), 2});
  ASSERT_TRUE(bus.read(1, xseries::kPresentPosition.address, 4).ok());
  std::vector<SyncWriteItem> items(1);
  items[0].id = 1;
  put_u32(items[0].data, 3500);  // beyond Max Position Limit 3000
  ASSERT_EQ(bus.sync_write(xseries::kGoalPosition.address, 4, items), TxStatus::kOk);
  ASSERT_TRUE(bus.ping(1).ok());  // the sync write was handled before this answer
  EXPECT_EQ(violations(pty).goal_outside_limits, 1u);
}

TEST(SimulatedChain, TellsItsGoalObserverOfEveryGoalTakenWithTheTimeOfItsBytes) {
  SimulatedChain chain(chain_specs(2));
  std::vector<std::tuple<std::uint8_t, std::int32_t, std::int64_t>> goals;
  chain.set_goal_observer([&](std::uint8_t id, std::int32_t ticks, std::int64_t t) {
    goals.emplace_back(id, ticks, t);
  });
  std::vector<SyncWriteItem> items(2);
  items[0].id = 1;
  put_u32(items[0].data, 2100);
  items[1].id = 2;
  put_u32(items[1].data, 3500);  // beyond Max Position Limit 3000: not taken
  (void)chain.receive(encode_sync_write(xseries::kGoalPosition.address, 4, items), 5'000'000);
  Bytes one;
  put_u32(one, 1900);
  (void)chain.receive(encode_write(2, xseries::kGoalPosition.address, one), 7'000'000);
  using G = std::tuple<std::uint8_t, std::int32_t, std::int64_t>;
  EXPECT_EQ(goals, (std::vector<G>{G{1, 2100, 5'000'000}, G{2, 1900, 7'000'000}}));
}

TEST(DynamixelHand, ClampsGoalsOutsideTheTickLimitsAndNeverWritesThem) {
  PtyChain pty{SimulatedChain(chain_specs(12))};
  DynamixelHand hand(profile(), config_for(pty.device(), 12));
  hand.activate(monotonic_ns());
  Sink sink;
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kOk; }));
  std::vector<double> beyond(12, 0.5);
  beyond[0] = 1.7;   // 4400 ticks
  beyond[1] = -0.4;  // 200 ticks
  ASSERT_EQ(hand.write(beyond, {3, 0}, monotonic_ns()), WriteStatus::kAccepted);
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return servo(pty, 1).goals_written >= 2; }));
  EXPECT_EQ(servo(pty, 1).goal_ticks, 3000);
  EXPECT_EQ(servo(pty, 2).goal_ticks, 1000);
  EXPECT_EQ(servo(pty, 3).goal_ticks, 2000);
  EXPECT_EQ(hand.stats().goals_clamped, 2u);
  EXPECT_EQ(violations(pty).goal_outside_limits, 0u);
}

TEST(DynamixelHand, ACorruptedCrcGivesFaultNamingTheServoAndClearsThroughStarting) {
  PtyChain pty{SimulatedChain(chain_specs(12))};
  DynamixelHand hand(profile(), config_for(pty.device(), 12));
  hand.activate(monotonic_ns());
  Sink sink;
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kOk; }));
  pty.with_chain([](SimulatedChain& c) { c.set_corrupt_crc(7, true); });
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kFault; }));
  const std::string reason = hand.health(0).reason;
  EXPECT_NE(reason.find("servo 7: CRC error"), std::string::npos) << reason;
  EXPECT_GE(hand.stats().bus.crc_errors, 2u);
  EXPECT_EQ(hand.write(std::vector<double>(12, 0.3), {4, 0}, monotonic_ns()), WriteStatus::kFault);

  pty.with_chain([](SimulatedChain& c) { c.set_corrupt_crc(7, false); });
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health != Health::kFault; }));
  EXPECT_EQ(hand.health(0).health, Health::kStarting);
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kOk; }));
  EXPECT_EQ(hand.stats().faults, 1u);
}

TEST(DynamixelHand, ASilentServoGivesFaultNamingIt) {
  PtyChain pty{SimulatedChain(chain_specs(12))};
  DynamixelHand hand(profile(), config_for(pty.device(), 12));
  hand.activate(monotonic_ns());
  Sink sink;
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kOk; }));
  pty.with_chain([](SimulatedChain& c) { c.set_silent(3, true); });
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kFault; }));
  EXPECT_NE(hand.health(0).reason.find("servo 3: no status packet in 2 cycle(s) in a row"), std::string::npos)
      << hand.health(0).reason;
  // torque_off_on_fault: every other servo was torqued off.
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return !servo(pty, 12).torque; }));
}

TEST(DynamixelHand, AHardwareErrorBitGivesFaultNamingTheServoAndTheCause) {
  PtyChain pty{SimulatedChain(chain_specs(12))};
  DynamixelHand hand(profile(), config_for(pty.device(), 12));
  hand.activate(monotonic_ns());
  Sink sink;
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kOk; }));
  pty.with_chain([](SimulatedChain& c) { c.set_hardware_error(4, xseries::kErrOverload | xseries::kErrOverheating); });
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kFault; }));
  EXPECT_EQ(hand.health(0).reason, "servo 4: hardware error: overheating, overload");
}

TEST(DynamixelHand, AnUnplugGivesFaultAndAReplugResynchronisesFromTheMeasuredPoseWithoutAJump) {
  PtyChain pty{SimulatedChain(chain_specs(12)), ::testing::TempDir() + "dxl-replug-link"};
  DynamixelHand hand(profile(), config_for(pty.device(), 12));
  hand.activate(monotonic_ns());
  Sink sink;
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kOk; }));
  const std::vector<double> pose(12, 0.6);  // 2200 ticks
  ASSERT_EQ(hand.write(pose, {5, 0}, monotonic_ns()), WriteStatus::kAccepted);
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return std::abs(servo(pty, 1).position_ticks - 2200) < 3; }));

  pty.unplug();
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kFault; }));
  EXPECT_NE(hand.health(0).reason.find("bus lost on " + pty.device()), std::string::npos) << hand.health(0).reason;
  // Powered off while unplugged, the fingers were pushed 300 ticks: the old goal is now a jump.
  pty.replug(true, -300);
  pty.with_chain([](SimulatedChain& c) { c.reset_max_step(); });
  const std::size_t before = sink.got.size();
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kStarting; }));
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kOk; }));
  ASSERT_GT(sink.got.size(), before);
  EXPECT_NEAR(sink.got[before].joints[0], (1900.0 - 1000.0) / 2000.0, 2e-3);  // the moved pose
  EXPECT_EQ(hand.stats().reconnects, 1u);
  // The controller ramps from the measured pose: its first setpoint is that pose.
  ASSERT_EQ(hand.write(sink.got.back().joints.span(), {6, 0}, monotonic_ns()), WriteStatus::kAccepted);
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return servo(pty, 1).goals_written >= 3; }));
  const SimViolations v = violations(pty);
  EXPECT_LE(v.max_goal_step_ticks, 2) << "a goal far from the servo's position after the replug";
  EXPECT_EQ(v.goal_before_read, 0u);
  EXPECT_EQ(v.torque_before_read, 0u);
  EXPECT_GE(std::abs(2200 - static_cast<int>(servo(pty, 1).position_ticks)), 290);  // the old goal would have jumped
}

// The pose the chain holds while nothing moves it: servo j at 1500 + 37 j ticks.
double held(std::size_t j) { return (500.0 + 37.0 * static_cast<double>(j)) / 2000.0; }

// Every measurement from `from` on is the pose the chain holds (no goal was written): a reply
// of one servo taken for another's, or a torn one, would show as a jump here.
void expect_no_jump(const Sink& sink, std::size_t from) {
  for (std::size_t i = from; i < sink.got.size(); ++i) {
    for (std::size_t j = 0; j < 12; ++j) {
      ASSERT_NEAR(sink.got[i].joints[j], held(j), 1e-3) << "measurement " << i << ", joint " << j;
    }
  }
}

TEST(DynamixelHand, AFloodOfStatusPacketsIsCountedAndASilentServoStillGivesFault) {
  PtyChain pty{SimulatedChain(chain_specs(12))};
  DynamixelHand hand(profile(), config_for(pty.device(), 12));
  hand.activate(monotonic_ns());
  Sink sink;
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kOk; }));
  const std::size_t from = sink.got.size();
  // A device babbling well-formed status packets under id 200: three before every reply,
  // and one every few ms whatever is sent. Each stray packet is counted and none extends
  // the wait, so a servo that stops answering still ends the cycle (before, every stray
  // packet restarted the reply timeout: the cycle never returned).
  pty.with_chain([](SimulatedChain& c) { c.set_babble(3); });
  pty.flood(true);
  ASSERT_TRUE(cycle_until(
      hand, sink, [&] { return hand.stats().bus.wrong_id >= 100 && sink.got.size() > from + 3; }));
  EXPECT_EQ(hand.health(0).health, Health::kOk);
  pty.with_chain([](SimulatedChain& c) { c.set_silent(9, true); });
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kFault; }));
  EXPECT_NE(hand.health(0).reason.find("servo 9: no status packet"), std::string::npos)
      << hand.health(0).reason;
  pty.flood(false);
  EXPECT_GT(pty.flood_packets(), 0u);
  expect_no_jump(sink, from);
}

TEST(DynamixelHand, AServoAnsweringUnderAnotherIdGivesFaultAndItsPositionIsNeverTakenForTheOthers) {
  PtyChain pty{SimulatedChain(chain_specs(12))};
  DynamixelHand hand(profile(), config_for(pty.device(), 12));
  hand.activate(monotonic_ns());
  Sink sink;
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kOk; }));
  const std::size_t from = sink.got.size();
  // Servo 5 answers as 6: id 6 gets two answers, id 5 none.
  pty.with_chain([](SimulatedChain& c) { c.set_answer_as(5, 6); });
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kFault; }));
  const std::string reason = hand.health(0).reason;
  EXPECT_NE(reason.find("servo 5: no status packet"), std::string::npos) << reason;
  EXPECT_GE(hand.stats().bus.wrong_id, 2u);
  expect_no_jump(sink, from);

  pty.with_chain([](SimulatedChain& c) { c.set_answer_as(5, std::nullopt); });
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kOk; }));
  EXPECT_EQ(violations(pty).max_goal_step_ticks, 0);
  expect_no_jump(sink, from);
}

TEST(DynamixelHand, ATwiceAnsweredIdIsNotUsed) {
  // Bus level: two servos answer as id 2 (ids 1 and 2 asked, 1 answers as 2). Neither
  // answer can be told apart, so id 2's reply is refused, not the first one kept.
  PtyChain pty{SimulatedChain(chain_specs(3))};
  pty.with_chain([](SimulatedChain& c) { c.set_answer_as(1, 2); });
  SerialPort port;
  port.open(pty.device(), 4000000);
  DynamixelBus bus(port, {std::chrono::microseconds(50000), 0});
  const std::uint8_t ids[] = {1, 2, 3};
  const std::vector<Reply> r = bus.sync_read(xseries::kPresentPosition.address, 4, ids);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].status, TxStatus::kTimeout);
  EXPECT_EQ(r[1].status, TxStatus::kWrongId);
  EXPECT_TRUE(r[1].data.empty());
  ASSERT_TRUE(r[2].ok());
  EXPECT_EQ(get_u32(r[2].data, 0), 1500u + 2 * 37);
  EXPECT_EQ(bus.stats().wrong_id, 1u);
}

Reply good_reply(std::uint8_t id, std::uint32_t position) {
  Reply r;
  r.status = TxStatus::kOk;
  r.id = id;
  put_u32(r.data, position);
  return r;
}

TEST(SyncReadCollector, StraysNeverRestartTheWaitAndASecondAnswerSpoilsThatId) {
  const std::uint8_t ids[] = {1, 2, 3};
  SyncReadCollector c(ids, 4);
  BusStats stats;
  for (int i = 0; i < 50; ++i) EXPECT_FALSE(c.take(good_reply(200, 2048), stats));  // a flood
  EXPECT_TRUE(c.take(good_reply(2, 1111), stats));
  EXPECT_FALSE(c.take(good_reply(2, 2222), stats));  // id 2 again: neither is trusted
  Reply short_reply = good_reply(3, 0);
  short_reply.data.resize(2);
  EXPECT_TRUE(c.take(short_reply, stats));
  EXPECT_FALSE(c.complete());
  const std::vector<Reply> r = std::move(c).finish(TxStatus::kTimeout);
  EXPECT_EQ(r[0].status, TxStatus::kTimeout);
  EXPECT_EQ(r[1].status, TxStatus::kWrongId);
  EXPECT_TRUE(r[1].data.empty());
  EXPECT_EQ(r[2].status, TxStatus::kMalformed);
  EXPECT_EQ(stats.wrong_id, 51u);
  EXPECT_EQ(stats.malformed, 1u);
}

TEST(SyncReadCollector, ACrcErrorTakesItsIdsSlotOrTheFirstUnansweredOne) {
  const std::uint8_t ids[] = {4, 5, 6};
  SyncReadCollector c(ids, 4);
  BusStats stats;
  Reply crc;
  crc.status = TxStatus::kCrcError;
  crc.id = 6;
  EXPECT_TRUE(c.take(crc, stats));
  crc.id = 77;  // a damaged id byte
  EXPECT_TRUE(c.take(crc, stats));
  EXPECT_TRUE(c.take(good_reply(5, 3000), stats));
  EXPECT_TRUE(c.complete());
  const std::vector<Reply> r = std::move(c).finish(TxStatus::kTimeout);
  EXPECT_EQ(r[0].status, TxStatus::kCrcError);
  EXPECT_EQ(r[0].id, 4);
  EXPECT_TRUE(r[1].ok());
  EXPECT_EQ(get_u32(r[1].data, 0), 3000u);
  EXPECT_EQ(r[2].status, TxStatus::kCrcError);
}

TEST(DynamixelHand, AStatusErrorInTheSyncReadIsABadReplyNotAPosition) {
  PtyChain pty{SimulatedChain(chain_specs(12))};
  DynamixelHand hand(profile(), config_for(pty.device(), 12));
  hand.activate(monotonic_ns());
  Sink sink;
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kOk; }));
  const std::size_t from = sink.got.size();
  pty.with_chain([](SimulatedChain& c) { c.set_status_error(8, StatusError::kResultFail); });
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kFault; }));
  EXPECT_NE(hand.health(0).reason.find("servo 8: status error: result fail in 2 cycle(s) in a row"),
            std::string::npos)
      << hand.health(0).reason;
  pty.with_chain([](SimulatedChain& c) { c.set_status_error(8, StatusError::kNone); });
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kOk; }));
  expect_no_jump(sink, from);
}

TEST(DynamixelHand, ATornPacketIsACountedDropAndGivesFaultNamingTheServo) {
  PtyChain pty{SimulatedChain(chain_specs(12))};
  DynamixelHand hand(profile(), config_for(pty.device(), 12));
  hand.activate(monotonic_ns());
  Sink sink;
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kOk; }));
  const std::size_t from = sink.got.size();
  const BusStats before = hand.stats().bus;
  // Servo 4's status packet stops after its header, id and length: the parser waits for
  // the length it announced and takes servo 5's packet into it.
  pty.with_chain([](SimulatedChain& c) { c.set_torn(4, 9); });
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kFault; }));
  const std::string reason = hand.health(0).reason;
  EXPECT_NE(reason.find("servo 4: "), std::string::npos) << reason;
  const BusStats after = hand.stats().bus;
  EXPECT_GT(after.crc_errors + after.malformed + after.timeouts,
            before.crc_errors + before.malformed + before.timeouts);
  expect_no_jump(sink, from);

  pty.with_chain([](SimulatedChain& c) { c.set_torn(4, 0); });
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kOk; }));
  EXPECT_EQ(violations(pty).max_goal_step_ticks, 0);
  expect_no_jump(sink, from);
}

TEST(DynamixelHand, AnUnplugInTheMiddleOfASyncReadGivesFaultAndTheReplugNoJump) {
  PtyChain pty{SimulatedChain(chain_specs(12)), ::testing::TempDir() + "dxl-midcycle-link"};
  DynamixelConfig c = config_for(pty.device(), 12);
  c.fault_after_cycles = 1000;  // the silent servo below must not be the fault
  DynamixelHand hand(profile(), c);
  hand.activate(monotonic_ns());
  Sink sink;
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kOk; }));
  // Servo 12 goes silent: each Sync Read then waits 50 ms for it after the others answered.
  // The cable is pulled as soon as the chain has answered one such Sync Read, while the hand
  // waits in it.
  std::uint64_t packets = 0;
  pty.with_chain([&](SimulatedChain& ch) {
    ch.set_silent(12, true);
    packets = ch.packets_received();
  });
  std::atomic<bool> pulled{false};
  std::thread puller([&] {
    const std::int64_t deadline = monotonic_ns() + 10'000'000'000;
    while (monotonic_ns() < deadline) {
      std::uint64_t now_packets = 0;
      pty.with_chain([&](SimulatedChain& ch) { now_packets = ch.packets_received(); });
      if (now_packets > packets) break;
      sleep_until_monotonic(monotonic_ns() + 200'000);
    }
    pty.unplug();
    pulled = true;
  });
  const bool faulted = cycle_until(
      hand, sink, [&] { return pulled.load() && hand.health(0).health == Health::kFault; });
  puller.join();
  ASSERT_TRUE(faulted);
  EXPECT_NE(hand.health(0).reason.find("bus lost on " + pty.device()), std::string::npos)
      << hand.health(0).reason;
  EXPECT_EQ(hand.write(std::vector<double>(12, 0.3), {7, 0}, monotonic_ns()), WriteStatus::kFault);

  // Powered off meanwhile and pushed 200 ticks: the hand resynchronises from there.
  pty.with_chain([](SimulatedChain& ch) { ch.set_silent(12, false); });
  pty.replug(true, 200);
  pty.with_chain([](SimulatedChain& ch) { ch.reset_max_step(); });
  const std::size_t before = sink.got.size();
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kOk; }));
  ASSERT_GT(sink.got.size(), before);
  EXPECT_NEAR(sink.got.back().joints[0], (1700.0 - 1000.0) / 2000.0, 2e-3);
  const SimViolations v = violations(pty);
  EXPECT_LE(v.max_goal_step_ticks, 1);
  EXPECT_EQ(v.goal_before_read, 0u);
  EXPECT_EQ(v.torque_before_read, 0u);
}

TEST(DynamixelHand, APowerCutWithTheAdapterPluggedGivesFaultAndThePowerBackNoJump) {
  PtyChain pty{SimulatedChain(chain_specs(12))};
  DynamixelHand hand(profile(), config_for(pty.device(), 12));
  hand.activate(monotonic_ns());
  Sink sink;
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kOk; }));
  ASSERT_EQ(hand.write(std::vector<double>(12, 0.6), {9, 0}, monotonic_ns()), WriteStatus::kAccepted);
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return std::abs(servo(pty, 1).position_ticks - 2200) < 3; }));
  // The servos' supply goes: every servo silent, the USB adapter still there.
  pty.with_chain([](SimulatedChain& c) {
    for (std::uint8_t id = 1; id <= 12; ++id) c.set_silent(id, true);
  });
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kFault; }));
  EXPECT_NE(hand.health(0).reason.find("servo 1: no status packet"), std::string::npos) << hand.health(0).reason;
  // Back on, the fingers having sagged 250 ticks meanwhile: the servos rebooted with torque
  // off and their goal at where they are.
  pty.with_chain([](SimulatedChain& c) {
    c.power_cycle(-250);
    for (std::uint8_t id = 1; id <= 12; ++id) c.set_silent(id, false);
    c.reset_max_step();
  });
  const std::size_t before = sink.got.size();
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kOk; }));
  ASSERT_GT(sink.got.size(), before);
  EXPECT_NEAR(sink.got.back().joints[0], (1950.0 - 1000.0) / 2000.0, 2e-3);
  EXPECT_TRUE(servo(pty, 1).torque);
  const SimViolations v = violations(pty);
  EXPECT_LE(v.max_goal_step_ticks, 1) << "a goal far from where the servo sagged to";
  EXPECT_EQ(v.goal_before_read, 0u);
  EXPECT_EQ(v.torque_before_read, 0u);
}

TEST(DynamixelHand, DeactivateTurnsTorqueOffWhenConfigured) {
  PtyChain pty{SimulatedChain(chain_specs(12))};
  DynamixelHand hand(profile(), config_for(pty.device(), 12));
  hand.activate(monotonic_ns());
  Sink sink;
  ASSERT_TRUE(cycle_until(hand, sink, [&] { return hand.health(0).health == Health::kOk; }));
  ASSERT_TRUE(servo(pty, 5).torque);
  hand.deactivate();
  hand.deactivate();
  EXPECT_EQ(hand.write(std::vector<double>(12, 0.3), {8, 0}, monotonic_ns()),
            WriteStatus::kNotReady);
  // The sync write has no answer: wait for the chain to have handled it.
  const std::int64_t deadline = monotonic_ns() + 5'000'000'000;
  while (servo(pty, 12).torque && monotonic_ns() < deadline) sleep_until_monotonic(monotonic_ns() + 2'000'000);
  for (std::uint8_t id = 1; id <= 12; ++id) EXPECT_FALSE(servo(pty, id).torque) << int(id);
}

}  // namespace
