#pragma once
// teleop-hand-server's configuration file (--config, config/components/hand_server.yaml; every
// key is documented there), and the count of commands lost between the ones it received.

#include <cstdint>
#include <string>

#include "teleop/can/bus_config.hpp"
#include "teleop/hand/can_hand.hpp"
#include "teleop/hand/hand_controller.hpp"
#include "teleop/hand/profile.hpp"

namespace teleop::hand {

/// What the server's config file sets beside the hand profile's own hardware: section.
struct HandServerConfig {
  HandControllerConfig controller;  // its profile: the hand, with the file's rad overrides
  CanHandConfig can_hand;           // backend can
  can::BusConfig can;               // backend can: the `can:` section
};

/// Reads the server's config file for `profile` (an empty path: the defaults with `profile`).
/// The keys in rad (y_min_rad, y_max_rad, safe_pose_rad, safe_pose_speed_rad_s) override the
/// profile's limits, safe pose and ramp speed, and are refused for a profile in motor units;
/// a configured safe pose must lie within the (overridden) limits, and limits that no longer
/// fit the profile's CAN scale are refused. Unknown keys are refused.
/// @throws teleop::ConfigError naming file, key, value and what was expected.
HandServerConfig load_hand_server_config(const std::string& path, const HandProfile& profile);

/// Counts the commands lost on the way: the numbers skipped between two valid commands
/// received (Header.seq, +1 a command from one writer). A number at or below the last one
/// (a writer that restarted, or another writer) counts nothing and is the new reference.
class CommandSeqGaps {
 public:
  void on_valid(std::uint64_t seq) {
    if (have_ && seq > last_ + 1) lost_ += seq - last_ - 1;
    have_ = true;
    last_ = seq;
  }
  std::uint64_t lost() const { return lost_; }

 private:
  bool have_ = false;
  std::uint64_t last_ = 0;
  std::uint64_t lost_ = 0;
};

}  // namespace teleop::hand
