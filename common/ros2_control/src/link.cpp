#include "link.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>
#include <sstream>

#include <teleop/idl/ros2_std/standard_msgsPubSubTypes.h>

#include "teleop/core/error.hpp"
#include "teleop/core/file.hpp"
#include "teleop/core/log.hpp"

namespace teleop::ros2_control {

namespace detail {
extern const char* const kRos2ControlQosXml;
}

namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

constexpr const char* kParticipantProfile = "teleop_ros2_control_participant";
constexpr const char* kWriterProfile = "teleop_ros2_control_command";
constexpr const char* kReaderProfile = "teleop_ros2_control_joint_states";

std::string source_of(const Ros2ControlConfig& cfg) {
  return cfg.qos_file.empty() ? std::string("built-in config/qos/ros2_control.xml") : cfg.qos_file;
}

/// Loads the profiles of `cfg` once a process (Fast DDS refuses a profile name twice).
void load_profiles(const Ros2ControlConfig& cfg) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  const std::string source = source_of(cfg);
  const std::lock_guard lock(mutex);
  if (loaded.count(source)) return;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (cfg.qos_file.empty()) {
    if (factory->load_XML_profiles_string(detail::kRos2ControlQosXml,
                                          std::strlen(detail::kRos2ControlQosXml)) !=
        ReturnCode_t::RETCODE_OK) {
      throw ConfigError(source, "Fast DDS rejected the XML profiles");
    }
  } else {
    if (std::FILE* f = std::fopen(cfg.qos_file.c_str(), "r")) {
      std::fclose(f);
    } else {
      throw ConfigError(cfg.qos_file,
                        "cannot open the QoS profiles file (" + open_failure(cfg.qos_file) + ")");
    }
    if (factory->load_XML_profiles_file(cfg.qos_file) != ReturnCode_t::RETCODE_OK) {
      throw ConfigError(cfg.qos_file,
                        "Fast DDS could not load the XML profiles (invalid XML, or a profile "
                        "name loaded already; Fast DDS logs the details above)");
    }
  }
  loaded.insert(source);
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + v[i];
  return out;
}

std::int64_t elapsed_ns(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() -
                                                              since)
      .count();
}

std::string format_seconds(double s) {
  std::ostringstream out;
  out << s << " s";
  return out.str();
}

}  // namespace

struct Link::Dds {
  struct ReaderListener : fdds::DataReaderListener {
    Link* link = nullptr;
    void on_data_available(fdds::DataReader* r) override { link->on_joint_states(r); }
  };
  struct WriterListener : fdds::DataWriterListener {
    Link* link = nullptr;
    void on_publication_matched(fdds::DataWriter*,
                                const fdds::PublicationMatchedStatus& status) override {
      link->on_publication_matched(status.current_count);
    }
  };
  struct ParticipantListener : fdds::DomainParticipantListener {
    Link* link = nullptr;
    std::string topic;
    eprosima::fastrtps::rtps::GuidPrefix_t own;
    void on_publisher_discovery(fdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
      if (info.info.topicName().to_string() != topic) return;
      if (info.info.guid().guidPrefix == own) return;
      std::ostringstream guid;
      guid << info.info.guid();
      using Status = eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERY_STATUS;
      link->on_writer_discovered(topic, guid.str(), info.status != Status::REMOVED_WRITER);
    }
  };

  ReaderListener reader_listener;
  WriterListener writer_listener;
  ParticipantListener participant_listener;
  fdds::DomainParticipant* participant = nullptr;
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  fdds::Topic* command_topic = nullptr;
  fdds::Topic* states_topic = nullptr;
  fdds::DataWriter* writer = nullptr;
  fdds::DataReader* reader = nullptr;
  std::mutex write_mutex;  // one publish at a time (poll() and activate() threads)
  bool write_failed_logged = false;

  ~Dds() { destroy(); }
  void destroy() noexcept {
    const std::lock_guard lock(write_mutex);
    if (participant == nullptr) return;
    participant->set_listener(nullptr);
    if (reader != nullptr) reader->set_listener(nullptr);
    if (writer != nullptr) writer->set_listener(nullptr);
    participant->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
    participant = nullptr;
    writer = nullptr;
    reader = nullptr;
  }
};

Link::Link(Ros2ControlConfig config, std::vector<std::string> joints, std::string what)
    : cfg_(std::move(config)),
      joints_(std::move(joints)),
      what_(std::move(what)),
      matcher_(joints_, cfg_.ignored_joints),
      gate_(GateOptions{joints_.size(),
                        static_cast<std::int64_t>(std::llround(cfg_.stale_ms * 1e6)),
                        static_cast<std::int64_t>(std::llround(1e9 / cfg_.command_rate_hz)),
                        cfg_.refuse_other_publishers, cfg_.joint_states_topic,
                        cfg_.command_topic()}) {
  const std::string src = "ros2_control (" + what_ + ")";
  if (joints_.empty()) throw ConfigError(src, "joints", "[]", "at least one joint name");
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    if (std::count(joints_.begin(), joints_.end(), joints_[i]) != 1 || joints_[i].empty()) {
      throw ConfigError(src, "joints[" + std::to_string(i) + "]", joints_[i],
                        "a unique, non-empty joint name");
    }
  }
  if (cfg_.command_rate_hz < 100.0 || cfg_.command_rate_hz > 1000.0) {
    throw ConfigError(src, "command_rate_hz", std::to_string(cfg_.command_rate_hz),
                      "a number in [100, 1000]");
  }
  if (cfg_.joint_states_topic.empty() || cfg_.joint_states_topic.front() != '/') {
    throw ConfigError(src, "joint_states_topic", cfg_.joint_states_topic,
                      "an absolute topic name (/joint_states)");
  }
  const std::vector<std::string>& order =
      cfg_.controller_joints.empty() ? joints_ : cfg_.controller_joints;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const auto it = std::find(joints_.begin(), joints_.end(), order[i]);
    if (it == joints_.end() || order.size() != joints_.size()) {
      throw ConfigError(src, "controller_joints[" + std::to_string(i) + "]", order[i],
                        "a permutation of joints (" + join(joints_) + ")");
    }
    controller_order_.push_back(static_cast<std::size_t>(it - joints_.begin()));
  }
  command_wire_topic_ = "rt" + cfg_.command_topic();
  states_wire_topic_ = "rt" + cfg_.joint_states_topic;
}

Link::~Link() { deactivate(); }

std::string Link::describe() const {
  return "ros2_control " + what_ + ": " + cfg_.controller + " controller " + cfg_.controller_name +
         " (" + cfg_.command_type() + " on " + cfg_.command_topic() + " at " +
         std::to_string(static_cast<int>(cfg_.command_rate_hz)) + " Hz), state " +
         cfg_.joint_states_topic + " (stale after " +
         std::to_string(static_cast<int>(cfg_.stale_ms)) + " ms), " +
         std::to_string(joints_.size()) + " joints " + joints_.front() + ".." + joints_.back() +
         ", domain " + std::to_string(cfg_.domain);
}

void Link::activate(std::int64_t now_ns) {
  const auto start = std::chrono::steady_clock::now();
  deactivate();
  load_profiles(cfg_);
  const std::string source = source_of(cfg_);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos pqos = factory->get_default_participant_qos();
  if (factory->get_participant_qos_from_profile(kParticipantProfile, pqos) !=
      ReturnCode_t::RETCODE_OK) {
    throw ConfigError(source, std::string("no participant profile ") + kParticipantProfile);
  }
  pqos.name("teleop_" + what_ + "_ros2_control");

  auto dds = std::make_shared<Dds>();
  dds->reader_listener.link = this;
  dds->writer_listener.link = this;
  dds->participant_listener.link = this;
  dds->participant_listener.topic = command_wire_topic_;
  dds->participant = factory->create_participant(static_cast<fdds::DomainId_t>(cfg_.domain), pqos,
                                                 nullptr, fdds::StatusMask::none());
  if (dds->participant == nullptr) {
    throw ResourceError("ros2_control: cannot create the DDS participant on domain " +
                        std::to_string(cfg_.domain) + " (check " + source + ")");
  }
  dds->participant_listener.own = dds->participant->guid().guidPrefix;
  dds->participant->set_listener(&dds->participant_listener, fdds::StatusMask::none());
  dds->publisher = dds->participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  dds->subscriber = dds->participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (dds->publisher == nullptr || dds->subscriber == nullptr) {
    throw ResourceError("ros2_control: cannot create the DDS publisher or subscriber");
  }
  fdds::DataWriterQos wqos = dds->publisher->get_default_datawriter_qos();
  fdds::DataReaderQos rqos = dds->subscriber->get_default_datareader_qos();
  if (dds->publisher->get_datawriter_qos_from_profile(kWriterProfile, wqos) !=
      ReturnCode_t::RETCODE_OK) {
    throw ConfigError(source, std::string("no data_writer profile ") + kWriterProfile);
  }
  if (dds->subscriber->get_datareader_qos_from_profile(kReaderProfile, rqos) !=
      ReturnCode_t::RETCODE_OK) {
    throw ConfigError(source, std::string("no data_reader profile ") + kReaderProfile);
  }
  fdds::TypeSupport command_type(
      cfg_.controller_kind() == ControllerKind::kJointTrajectory
          ? static_cast<fdds::TopicDataType*>(
                new trajectory_msgs::msg::dds_::JointTrajectory_PubSubType())
          : new std_msgs::msg::dds_::Float64MultiArray_PubSubType());
  fdds::TypeSupport states_type(new sensor_msgs::msg::dds_::JointState_PubSubType());
  command_type.register_type(dds->participant);
  states_type.register_type(dds->participant);
  dds->command_topic = dds->participant->create_topic(command_wire_topic_, command_type.get_type_name(),
                                                      fdds::TOPIC_QOS_DEFAULT);
  dds->states_topic = dds->participant->create_topic(states_wire_topic_, states_type.get_type_name(),
                                                     fdds::TOPIC_QOS_DEFAULT);
  if (dds->command_topic == nullptr || dds->states_topic == nullptr) {
    throw ResourceError("ros2_control: cannot create the topics " + command_wire_topic_ + " and " +
                        states_wire_topic_);
  }
  {
    const std::lock_guard lock(mutex_);
    pending_.reset();
    latest_.reset();
    seen_any_state_ = false;
    last_drop_.reset();
    last_mismatch_.clear();
    other_writers_.clear();
    counters_.subscribers = 0;
    gate_ = CommandGate(GateOptions{joints_.size(),
                                    static_cast<std::int64_t>(std::llround(cfg_.stale_ms * 1e6)),
                                    static_cast<std::int64_t>(std::llround(1e9 / cfg_.command_rate_hz)),
                                    cfg_.refuse_other_publishers, cfg_.joint_states_topic,
                                    cfg_.command_topic()});
    gate_.set_subscribers(0);
  }
  dds->writer = dds->publisher->create_datawriter(dds->command_topic, wqos, &dds->writer_listener,
                                                  fdds::StatusMask::publication_matched());
  dds->reader = dds->subscriber->create_datareader(dds->states_topic, rqos, &dds->reader_listener,
                                                   fdds::StatusMask::data_available());
  if (dds->writer == nullptr || dds->reader == nullptr) {
    throw ResourceError("ros2_control: cannot create the writer of " + command_wire_topic_ +
                        " or the reader of " + states_wire_topic_ + " (check " + source + ")");
  }
  dds_ = std::move(dds);

  // Wait for a valid state and the controller's subscription.
  std::unique_lock lock(mutex_);
  const auto deadline =
      start + std::chrono::microseconds(std::llround(cfg_.start_timeout_s * 1e6));
  cv_.wait_until(lock, deadline, [this] {
    return (pending_.has_value() && counters_.subscribers > 0) ||
           last_drop_ == MatchResult::kNameMismatch;
  });
  std::string problem;
  if (last_drop_ == MatchResult::kNameMismatch) {
    problem = "the joints of " + cfg_.joint_states_topic + " are not the " + what_ + "'s: " +
              last_mismatch_ + " (configured: " + join(joints_) + ")";
  } else if (!pending_) {
    problem = !seen_any_state_
                  ? "no sensor_msgs/msg/JointState on " + cfg_.joint_states_topic + " (DDS " +
                        states_wire_topic_ + ", domain " + std::to_string(cfg_.domain) +
                        ") within " + format_seconds(cfg_.start_timeout_s) +
                        ": is the joint_state_broadcaster active, on this ROS_DOMAIN_ID?"
                  : "no valid " + cfg_.joint_states_topic + " within " +
                        format_seconds(cfg_.start_timeout_s) + ": " +
                        std::to_string(counters_.states_received) + " received, every one " +
                        match_result_name(last_drop_.value_or(MatchResult::kNonFinite));
  } else if (counters_.subscribers == 0) {
    problem = "no subscriber on " + cfg_.command_topic() + " (" + cfg_.command_type() +
              ", DDS " + command_wire_topic_ + ") within " + format_seconds(cfg_.start_timeout_s) +
              ": is the " + cfg_.controller + " controller " + cfg_.controller_name +
              " loaded and active?";
  }
  if (!problem.empty()) {
    lock.unlock();
    deactivate();
    throw ResourceError("ros2_control " + what_ + ": " + problem);
  }
  take_pending_locked(now_ns + elapsed_ns(start));
  const std::size_t others = other_writers_.size();
  lock.unlock();
  log::info(describe(), ": active, measured pose known",
            others ? " (" + std::to_string(others) + " other publisher(s) on the command topic)"
                   : std::string());
}

void Link::deactivate() noexcept {
  std::shared_ptr<Dds> dds;
  {
    const std::lock_guard lock(mutex_);
    dds = std::move(dds_);
  }
  if (dds) dds->destroy();  // no callback runs after this returns
}

void Link::take_pending_locked(std::int64_t stamp_ns) {
  if (!pending_) return;
  pending_->applied = last_published_tag_;
  gate_.on_state(pending_->q, stamp_ns);
  latest_ = std::move(pending_);
  pending_.reset();
}

std::optional<Link::State> Link::poll(std::int64_t now_ns, std::chrono::microseconds timeout) {
  std::optional<State> got;
  std::optional<Outgoing> out;
  {
    std::unique_lock lock(mutex_);
    if (!dds_) return std::nullopt;
    if (pending_) {
      take_pending_locked(now_ns);
      got = latest_;
    }
    out = gate_.due(now_ns);
    if (!got && !out && timeout.count() > 0) {
      std::int64_t wait_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
      if (gate_.next_due_ns() > now_ns) wait_ns = std::min(wait_ns, gate_.next_due_ns() - now_ns);
      const auto start = std::chrono::steady_clock::now();
      cv_.wait_for(lock, std::chrono::nanoseconds(wait_ns), [this] { return pending_.has_value(); });
      const std::int64_t t = now_ns + elapsed_ns(start);
      if (pending_) {
        take_pending_locked(t);
        got = latest_;
      }
      out = gate_.due(t);
    }
  }
  if (out) publish(*out);
  return got;
}

std::optional<Link::State> Link::latest() const {
  const std::lock_guard lock(mutex_);
  return latest_;
}

void Link::publish(const Outgoing& out) {
  std::shared_ptr<Dds> dds;
  {
    const std::lock_guard lock(mutex_);
    dds = dds_;
  }
  if (dds == nullptr) return;
  bool ok = false;
  {
    const std::lock_guard write_lock(dds->write_mutex);
    if (dds->writer == nullptr) return;  // deactivated meanwhile
    if (cfg_.controller_kind() == ControllerKind::kJointTrajectory) {
      trajectory_msgs::msg::dds_::JointTrajectory_ msg;
      msg.joint_names(joints_);  // header.stamp zero: the controller starts it at once
      trajectory_msgs::msg::dds_::JointTrajectoryPoint_ point;
      point.positions(out.q);
      if (cfg_.send_velocities) point.velocities(out.qd);
      const auto ns = std::llround(cfg_.time_from_start_s * 1e9);
      point.time_from_start().sec(static_cast<std::int32_t>(ns / 1'000'000'000));
      point.time_from_start().nanosec(static_cast<std::uint32_t>(ns % 1'000'000'000));
      msg.points().push_back(std::move(point));
      ok = dds->writer->write(&msg);
    } else {
      std_msgs::msg::dds_::Float64MultiArray_ msg;
      msg.data().resize(controller_order_.size());
      for (std::size_t i = 0; i < controller_order_.size(); ++i) {
        msg.data()[i] = out.q[controller_order_[i]];
      }
      ok = dds->writer->write(&msg);
    }
    if (!ok && !dds->write_failed_logged) {
      dds->write_failed_logged = true;
      log::warn("ros2_control ", what_, ": a write on ", command_wire_topic_,
                " failed (logged once)");
    }
  }
  const std::lock_guard lock(mutex_);
  if (ok) {
    ++counters_.commands_published;
    last_published_tag_ = out.tag;
  }
}

hardware::WriteStatus Link::write(std::span<const double> q, std::span<const double> qd,
                                  const hardware::SetpointTag& tag, std::int64_t now_ns) {
  const std::lock_guard lock(mutex_);
  if (!dds_) {
    ++counters_.writes_refused;
    return hardware::WriteStatus::kNotReady;
  }
  const hardware::WriteStatus s = gate_.write(q, qd, tag, now_ns);
  if (s != hardware::WriteStatus::kAccepted) ++counters_.writes_refused;
  return s;
}

hardware::HealthReport Link::health(std::int64_t now_ns) const {
  const std::lock_guard lock(mutex_);
  if (!dds_) return {hardware::Health::kStarting, "ros2_control " + what_ + ": not active"};
  return gate_.health(now_ns);
}

Ros2ControlCounters Link::counters() const {
  const std::lock_guard lock(mutex_);
  Ros2ControlCounters c = counters_;
  c.other_publishers = static_cast<int>(other_writers_.size());
  c.other_publishers_seen = other_writers_ever_.size();
  return c;
}

void Link::on_joint_states(fdds::DataReader* reader) {
  sensor_msgs::msg::dds_::JointState_ msg;
  fdds::SampleInfo info;
  std::vector<double> q, qd;
  while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    const MatchResult r = matcher_.extract(msg.name(), msg.position(), msg.velocity(), q, qd);
    bool log_it = false;
    {
      const std::lock_guard lock(mutex_);
      ++counters_.states_received;
      seen_any_state_ = true;
      switch (r) {
        case MatchResult::kOk:
          ++counters_.states_used;
          pending_ = State{q, qd, std::nullopt};
          break;
        case MatchResult::kNameMismatch:
          log_it = counters_.dropped_name_mismatch++ == 0;
          last_mismatch_ = matcher_.check(msg.name()).describe();
          break;
        case MatchResult::kSizeMismatch:
          log_it = counters_.dropped_size_mismatch++ == 0;
          break;
        case MatchResult::kNonFinite:
          log_it = counters_.dropped_non_finite++ == 0;
          break;
      }
      if (r != MatchResult::kOk) last_drop_ = r;
    }
    if (log_it) {
      log::warn("ros2_control ", what_, ": dropped a ", cfg_.joint_states_topic, " sample (",
                match_result_name(r),
                r == MatchResult::kNameMismatch ? ": " + matcher_.check(msg.name()).describe()
                                                : std::string(),
                "); further ones are counted");
    }
    cv_.notify_all();
  }
}

void Link::on_publication_matched(int current_count) {
  {
    const std::lock_guard lock(mutex_);
    counters_.subscribers = current_count;
    gate_.set_subscribers(current_count);
  }
  cv_.notify_all();
}

void Link::on_writer_discovered(const std::string& topic, const std::string& guid, bool present) {
  bool added = false;
  {
    const std::lock_guard lock(mutex_);
    if (present) {
      added = other_writers_.insert(guid).second;
      other_writers_ever_.insert(guid);
    } else {
      other_writers_.erase(guid);
    }
    gate_.set_other_publishers(static_cast<int>(other_writers_.size()),
                               other_writers_.empty() ? std::string() : *other_writers_.begin());
  }
  if (added) {
    log::warn("ros2_control ", what_, ": another publisher on ", topic, " (writer ", guid, ")",
              cfg_.refuse_other_publishers ? ": not commanding while it is there"
                                           : " (refuse_other_publishers: false)");
  } else if (!present) {
    log::info("ros2_control ", what_, ": the other publisher on ", topic, " (writer ", guid,
              ") is gone");
  }
}

}  // namespace teleop::ros2_control
