#pragma once
// The latest of each robot-side message, for teleop-monitor's web view (docs/webview.md) and
// its --trace: the last hand command and state, the arm state, and when each server's status
// last changed. A fixed size (a few joint vectors), replaced in place on the readers'
// threads. Thread-safe (one mutex).

#include <nlohmann/json.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <teleop/idl/teleopPubSubTypes.h>

#include "teleop/webview/live.hpp"

namespace teleop::monitoring {

class LiveState {
 public:
  void on_hand_command(const HandCommand& c);
  void on_hand_state(const HandState& s);
  void on_arm_state(const ArmState& s);

  /// --trace's header line once a hand command came, with its joint count: `t_s`, then
  /// `commanded_0..` and `measured_0..` (that many each), then `arm_target_x,y,z` and
  /// `arm_ee_x,y,z`; nullopt before.
  std::optional<std::pair<std::string, std::size_t>> trace_header() const;
  /// One row of --trace: `t_s`, then the hand's commanded and measured joints (`joints`
  /// columns each, empty where the message has fewer), then the arm's target and flange
  /// positions (m, empty before an arm state); numbers with 9 significant digits. Nothing
  /// before a hand command and a hand state came.
  std::optional<std::string> trace_row(double t_s, std::size_t joints) const;
  /// The joints of the latest hand command (0 before any).
  std::size_t commanded_joints() const;

  /// Adds {"hand": {...}, "arm": {...}, "servers": {...}, "timeline_window_s"} to the
  /// snapshot `j` (docs/webview.md); `now_ns` CLOCK_REALTIME.
  void add_to(nlohmann::json& j, std::int64_t now_ns) const;

 private:
  using Pose7 = std::array<double, 7>;  // x y z (m), w x y z
  static Pose7 pose_of(const Pose& p);
  static nlohmann::json pose_json(const Pose7& p);
  struct Server {
    std::string status, source;
    std::int64_t since_ns = 0, last_ns = 0;
    std::uint64_t changes = 0;
    webview::StatusTimeline timeline{60.0, 240};  // the last 60 s, at most 240 segments
    void update(const char* s, std::int64_t stamp, std::string from);
    nlohmann::json json(std::int64_t now) const;
  };
  struct Command {
    bool seen = false;
    std::int64_t stamp_ns = 0;
    std::string source;
    MappingMode mode = MODE_JOINT;
    int grasp_type = 0;
    double progress = 0.0;
    std::array<double, 9> alpha{};
    std::vector<double> joints;
  };
  mutable std::mutex mutex_;
  Command command_;
  std::vector<double> hand_joints_, arm_joints_;
  std::int64_t arm_stamp_ns_ = 0;  // 0: no arm state yet
  Pose7 arm_ee_{}, arm_target_{};
  Server hand_, arm_;
};

}  // namespace teleop::monitoring
