#include "teleop/ros2_control/backend.hpp"

#include <vector>

#include "link.hpp"
#include "teleop/core/error.hpp"

namespace teleop::ros2_control {

// ---- arm ----

Ros2ControlArm::Ros2ControlArm(Ros2ControlConfig config, std::vector<std::string> joint_names)
    : link_(std::make_unique<Link>(std::move(config), std::move(joint_names), "arm")) {}

Ros2ControlArm::~Ros2ControlArm() = default;

std::string Ros2ControlArm::describe() const { return link_->describe(); }
void Ros2ControlArm::activate(std::int64_t now_ns) { link_->activate(now_ns); }
void Ros2ControlArm::deactivate() noexcept { link_->deactivate(); }

std::optional<hardware::ArmMeasurement> Ros2ControlArm::read(std::int64_t now_ns,
                                                             std::chrono::microseconds timeout) {
  (void)link_->poll(now_ns, timeout);
  const std::optional<Link::State> s = link_->latest();
  if (!s) return std::nullopt;
  hardware::ArmMeasurement m;
  m.q = Eigen::Map<const Eigen::VectorXd>(s->q.data(), static_cast<Eigen::Index>(s->q.size()));
  m.qd = Eigen::Map<const Eigen::VectorXd>(s->qd.data(), static_cast<Eigen::Index>(s->qd.size()));
  return m;
}

hardware::WriteStatus Ros2ControlArm::write(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                            std::int64_t now_ns) {
  return link_->write(std::span<const double>(q.data(), static_cast<std::size_t>(q.size())),
                      std::span<const double>(qd.data(), static_cast<std::size_t>(qd.size())),
                      hardware::SetpointTag{}, now_ns);
}

hardware::HealthReport Ros2ControlArm::health(std::int64_t now_ns) const {
  return link_->health(now_ns);
}
Ros2ControlCounters Ros2ControlArm::counters() const { return link_->counters(); }
const Ros2ControlConfig& Ros2ControlArm::config() const { return link_->config(); }

// ---- hand ----

namespace {
std::vector<std::string> hand_joint_names(const Ros2ControlConfig& cfg,
                                          const hand::HandProfile& profile) {
  std::vector<std::string> names;
  for (const hand::JointProfile& j : profile.joints) names.push_back(j.name);
  if (cfg.joints.empty()) return names;
  if (cfg.joints.size() != names.size()) {
    throw ConfigError("ros2_control (hand)", "joints", std::to_string(cfg.joints.size()) + " names",
                      std::to_string(names.size()) + " names, one per joint of hand profile '" +
                          profile.name + "', in its order");
  }
  return cfg.joints;
}
}  // namespace

Ros2ControlHand::Ros2ControlHand(Ros2ControlConfig config, const hand::HandProfile& profile) {
  std::vector<std::string> names = hand_joint_names(config, profile);
  link_ = std::make_unique<Link>(std::move(config), std::move(names), "hand");
}

Ros2ControlHand::~Ros2ControlHand() = default;

std::string Ros2ControlHand::describe() const { return link_->describe(); }
void Ros2ControlHand::activate(std::int64_t now_ns) { link_->activate(now_ns); }
void Ros2ControlHand::deactivate() noexcept { link_->deactivate(); }

void Ros2ControlHand::cycle(std::int64_t now_ns, std::chrono::microseconds timeout,
                            hardware::HandMeasurementSink& sink) {
  const std::optional<Link::State> s = link_->poll(now_ns, timeout);
  if (!s) return;
  hardware::HandMeasurement m;
  m.joints = hand::JointVector::of(s->q);
  m.applied = s->applied;
  sink.on_measurement(m, now_ns);
}

hardware::WriteStatus Ros2ControlHand::write(std::span<const double> setpoint,
                                             const hardware::SetpointTag& tag,
                                             std::int64_t now_ns) {
  return link_->write(setpoint, {}, tag, now_ns);
}

hardware::HealthReport Ros2ControlHand::health(std::int64_t now_ns) const {
  return link_->health(now_ns);
}
std::string Ros2ControlHand::summary() const { return summary_of(link_->counters()); }
Ros2ControlCounters Ros2ControlHand::counters() const { return link_->counters(); }
const Ros2ControlConfig& Ros2ControlHand::config() const { return link_->config(); }

std::string summary_of(const Ros2ControlCounters& c) {
  const auto n = [](std::uint64_t v) { return std::to_string(v); };
  return "ros2_control: " + n(c.states_received) + " joint states received, " + n(c.states_used) +
         " used (" + n(c.dropped_non_finite) + " with a NaN or infinite value dropped, " +
         n(c.dropped_name_mismatch) + " with other names, " + n(c.dropped_size_mismatch) +
         " of other lengths); " + n(c.commands_published) + " commands published, " +
         n(c.writes_refused) + " refused; " + n(c.other_publishers_seen) +
         " other publisher(s) seen on the command topic";
}

}  // namespace teleop::ros2_control
