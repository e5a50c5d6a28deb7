// teleop-hand-sim: the SIMULATED hand at the far end of the CAN bus (docs/can-protocol.md),
// of a hand profile (--hand sah|adapt|FILE, docs/hands.md; the SAH by default). The hand is
// teleop::hand_sim::SimulatedCanHand (common/hand_sim), which says what it does; this
// component is the flags, the configuration, the bus and the loop around it. No DDS: it talks
// CAN only, as the real hand does.
//
// Fault injection (flags), for the tests of the host's fail-safe behaviour:
//   --stop-heartbeat-after S   stop sending heartbeats S s after start
//   --drop-frames N --drop-after-commands M   ignore N setpoint frames once M commands applied
//   --bus-off-at S --bus-off-for D   (udp bus only) send a simulated bus-off error frame at
//                              S s, and "controller restarted" D s later
//   --freeze-after S           from S s on the joints stop following (the hand reports kFrozen)
//   --no-profile-announce      the 3-byte heartbeat of a hand that predates profiles

#include <memory>
#include <string>

#include "teleop/app/app.hpp"
#include "teleop/can/bus_config.hpp"
#include "teleop/config/hand_profile.hpp"
#include "teleop/core/log.hpp"
#include "teleop/core/shutdown.hpp"
#include "teleop/core/time.hpp"
#include "teleop/hand_sim/simulated_can_hand.hpp"

int main(int argc, char** argv) {
  using namespace teleop;
  CLI::App cli{"teleop-hand-sim: a SIMULATED hand (SAH, ADAPT, ...) at the far end of the CAN bus"};
  app::CommonOptions common;
  app::add_common_options(cli, common);
  hand_sim::HandSimFaults faults;
  cli.add_option("--stop-heartbeat-after", faults.stop_heartbeat_after_s,
                 "fault: stop the heartbeat S s after start")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--drop-frames", faults.drop_frames, "fault: ignore N received setpoint frames")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--drop-after-commands", faults.drop_after_commands,
                 "fault: ... once M commands were applied")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--bus-off-at", faults.bus_off_at_s,
                 "fault (udp bus): simulated bus-off S s after start")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--bus-off-for", faults.bus_off_for_s,
                 "fault: ... and controller restart D s later")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--freeze-after", faults.freeze_after_s,
                 "fault: joints stop following S s after start")
      ->check(CLI::NonNegativeNumber);
  cli.add_flag("!--no-profile-announce", faults.announce_profile,
               "send the 3-byte heartbeat of a hand that predates profiles (taken for an SAH)");
  std::string hand_profile;
  cli.add_option("--hand", hand_profile,
                 "the hand to simulate: a built-in profile (sah, the default; adapt) or a "
                 "profile file (config/hands/*.yaml, docs/hands.md)");
  return app::run(cli, argc, argv, "hand-sim", common, [&] {
    const hand_sim::HandSimConfig config =
        hand_sim::load_hand_sim_config(common.config, config::resolve_hand_profile(hand_profile));
    const std::unique_ptr<can::Bus> bus =
        can::open_bus(config.can, can::BusEnd::kHand, common.domain);
    hand_sim::SimulatedCanHand hand(config, faults, *bus);
    log::info("SIMULATED hand, profile ", config.profile.describe(), ", lag ",
              hand.time_constant_s() * 1e3, " ms, on ", bus->describe(),
              faults.announce_profile ? "" : "; heartbeats without the profile");
    hand.start(monotonic_ns());
    while (!shutdown_requested()) {
      if (const auto frame = bus->receive(1)) hand.on_frame(*frame, monotonic_ns());
      hand.tick(monotonic_ns());
    }
    const hand_sim::HandSimCounters& n = hand.counters();
    log::info("applied ", n.applied, " commands; refused ", n.refused_range, " out of range and ",
              n.refused_stale, " stale; ", n.bad_segments, " bad segments, ", n.dropped,
              " frames dropped by fault injection");
    return app::kExitOk;
  });
}
