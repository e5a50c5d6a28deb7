#include "teleop/dds/participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <mutex>
#include <optional>
#include <set>
#include <string_view>

#include "teleop/core/file.hpp"

namespace teleop::dds {

namespace detail {
extern const char* const kDefaultQosXml;
}

namespace {
constexpr const char* kParticipantProfile = "teleop_participant";
using eprosima::fastrtps::types::ReturnCode_t;

/// What a QoS file must define (docs/qos.md), so that the servers never run on Fast DDS's
/// built-in defaults, which have no deadline.
constexpr const char* kExpectedProfiles =
    "expected a teleop QoS file: the participant profile teleop_participant, and data_reader "
    "profiles (named like the topic, or is_default_profile) giving teleop/hand/command and "
    "teleop/arm/command a deadline; see config/qos/default.xml";

/// The missing parts, "; "-separated; empty when the file has what kExpectedProfiles says.
std::string missing_profiles(bool has_participant_profile,
                             const std::function<fdds::DataReaderQos(const std::string&)>& reader) {
  std::string missing;
  const auto add = [&](const std::string& what) {
    missing += (missing.empty() ? "" : "; ") + what;
  };
  if (!has_participant_profile) add("no participant profile teleop_participant");
  for (const char* topic : {kHandCommand.name, kArmCommand.name}) {
    if (reader(topic).deadline().period == eprosima::fastrtps::c_TimeInfinite) {
      add(std::string("no deadline on the data_reader QoS of ") + topic);
    }
  }
  return missing;
}

/// Fast DDS's multicast discovery port of `domain` (RTPS: PB 7400 + DG 250 x domain + d0 0).
constexpr int discovery_port(int domain) { return 7400 + 250 * domain; }

/// Warns when a socket that Fast DDS cannot share holds the domain's multicast discovery
/// port: Fast DDS 2.9 then discovers nobody and says nothing. Fast DDS's own listeners bind it
/// with SO_REUSEADDR, so a probe with it succeeds beside them; an ordinary socket (for domains
/// above 101 the port lies in Linux's ephemeral range, where any outgoing socket may take it)
/// makes it fail. A warning, not an error: a profile may discover by unicast only.
void warn_if_discovery_port_held(int domain) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return;
  const int one = 1;
  (void)::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  a.sin_port = htons(static_cast<std::uint16_t>(discovery_port(domain)));
  const bool held = ::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0 &&
                    errno == EADDRINUSE;
  ::close(fd);
  if (!held) return;
  log::warn("DDS domain ", domain, ": UDP port ", discovery_port(domain),
            ", its multicast discovery port, is held by a socket that is not Fast DDS's; with "
            "multicast discovery this participant will find no other (see which process: "
            "ss -uapn 'sport = :", discovery_port(domain), "'; domains 0 to 101 keep their "
            "ports below the ephemeral range, docs/deploy.md)");
}
std::int64_t ns_of(const eprosima::fastrtps::Duration_t& d) {
  return d == eprosima::fastrtps::c_TimeInfinite ? -1 : static_cast<std::int64_t>(d.to_ns());
}

WriterId guid_to_id(const eprosima::fastrtps::rtps::GUID_t& g) {
  WriterId id{};
  std::memcpy(id.data(), g.guidPrefix.value, 12);
  std::memcpy(id.data() + 12, g.entityId.value, 4);
  return id;
}

/// The remote side's QoS as discovery carries it (WriterQos and ReaderQos have these fields).
template <typename RtpsQos>
MatchQos match_qos_of(const RtpsQos& q) {
  MatchQos m;
  m.reliable = q.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS;
  m.durability = static_cast<int>(q.m_durability.kind);
  m.exclusive = q.m_ownership.kind == fdds::EXCLUSIVE_OWNERSHIP_QOS;
  m.deadline_ns = ns_of(q.m_deadline.period);
  m.liveliness = static_cast<int>(q.m_liveliness.kind);
  m.lease_ns = ns_of(q.m_liveliness.lease_duration);
  return m;
}

template <typename DdsQos>
MatchQos match_qos_dds(const DdsQos& q) {
  MatchQos m;
  m.reliable = q.reliability().kind == fdds::RELIABLE_RELIABILITY_QOS;
  m.durability = static_cast<int>(q.durability().kind);
  m.exclusive = q.ownership().kind == fdds::EXCLUSIVE_OWNERSHIP_QOS;
  m.deadline_ns = ns_of(q.deadline().period);
  m.liveliness = static_cast<int>(q.liveliness().kind);
  m.lease_ns = ns_of(q.liveliness().lease_duration);
  return m;
}
}  // namespace

MatchQos match_qos(const fdds::DataWriterQos& qos) { return match_qos_dds(qos); }
MatchQos match_qos(const fdds::DataReaderQos& qos) { return match_qos_dds(qos); }

std::string policy_name(fdds::QosPolicyId_t id) {
  switch (id) {
    case fdds::DURABILITY_QOS_POLICY_ID: return "DURABILITY";
    case fdds::DEADLINE_QOS_POLICY_ID: return "DEADLINE";
    case fdds::OWNERSHIP_QOS_POLICY_ID: return "OWNERSHIP";
    case fdds::LIVELINESS_QOS_POLICY_ID: return "LIVELINESS";
    case fdds::RELIABILITY_QOS_POLICY_ID: return "RELIABILITY";
    case fdds::DISABLEPOSITIVEACKS_QOS_POLICY_ID: return "DISABLE_POSITIVE_ACKS";
    default: return "policy #" + std::to_string(static_cast<int>(id));
  }
}

WriterId guid_of(const fdds::InstanceHandle_t& handle) {
  WriterId id;
  std::memcpy(id.data(), static_cast<const eprosima::fastrtps::rtps::octet*>(handle.value),
              id.size());
  return id;
}

/// Discovery of remote participants and endpoints, handed to the PeerWatch.
class Participant::DiscoveryListener : public fdds::DomainParticipantListener {
 public:
  explicit DiscoveryListener(PeerWatch& peers) : peers_(peers) {}
  void on_participant_discovery(fdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERY_STATUS;
    const WriterId guid = guid_to_id(info.info.m_guid);
    if (info.status == Status::DISCOVERED_PARTICIPANT ||
        info.status == Status::CHANGED_QOS_PARTICIPANT) {
      peers_.participant_discovered(guid, info.info.m_participantName.to_string());
    } else if (info.status == Status::REMOVED_PARTICIPANT ||
               info.status == Status::DROPPED_PARTICIPANT) {
      peers_.participant_left(guid);
    }
  }
  void on_publisher_discovery(fdds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERY_STATUS;
    const WriterId guid = guid_to_id(info.info.guid());
    if (info.status == Status::DISCOVERED_WRITER || info.status == Status::CHANGED_QOS_WRITER) {
      peers_.remote_discovered({guid, true, info.info.topicName().to_string(),
                                info.info.typeName().to_string(), match_qos_of(info.info.m_qos)});
    } else if (info.status == Status::REMOVED_WRITER) {
      peers_.remote_left(guid);
    }
  }
  void on_subscriber_discovery(fdds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    using Status = eprosima::fastrtps::rtps::ReaderDiscoveryInfo::DISCOVERY_STATUS;
    const WriterId guid = guid_to_id(info.info.guid());
    if (info.status == Status::DISCOVERED_READER || info.status == Status::CHANGED_QOS_READER) {
      peers_.remote_discovered({guid, false, info.info.topicName().to_string(),
                                info.info.typeName().to_string(), match_qos_of(info.info.m_qos)});
    } else if (info.status == Status::REMOVED_READER) {
      peers_.remote_left(guid);
    }
  }

 private:
  PeerWatch& peers_;
};

Participant::Participant(const ParticipantOptions& options) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // Load the profiles first: QoS read before this would be Fast DDS's built-in defaults.
  // Fast DDS refuses to load a profile name twice, so each source is loaded once a process.
  qos_source_ = options.qos_file.empty() ? "built-in config/qos/default.xml" : options.qos_file;
  static std::mutex loaded_mutex;
  static std::set<std::string> loaded;
  const std::lock_guard loaded_lock(loaded_mutex);
  if (!loaded.count(qos_source_)) {
    if (!loaded.empty()) {
      throw ConfigError(qos_source_, "a second QoS profiles file in one process (" +
                                         *loaded.begin() + " is loaded already)");
    }
    if (options.qos_file.empty()) {
      if (factory->load_XML_profiles_string(detail::kDefaultQosXml,
                                            std::strlen(detail::kDefaultQosXml)) !=
          ReturnCode_t::RETCODE_OK) {
        throw ConfigError("built-in default.xml", "Fast DDS rejected the XML profiles");
      }
    } else {
      if (std::FILE* f = std::fopen(options.qos_file.c_str(), "r")) {
        std::fclose(f);
      } else {
        throw ConfigError(options.qos_file, "cannot open the QoS profiles file (" +
                                                open_failure(options.qos_file) + ")");
      }
      if (factory->load_XML_profiles_file(options.qos_file) != ReturnCode_t::RETCODE_OK) {
        throw ConfigError(options.qos_file,
                          "Fast DDS could not load the XML profiles (missing file or invalid "
                          "XML; Fast DDS logs the details above)");
      }
    }
    loaded.insert(qos_source_);
  }
  if (options.domain < 0 || options.domain > 232) {
    throw ConfigError("--domain", "domain", std::to_string(options.domain),
                      "a DDS domain id in [0, 232]");
  }

  fdds::DomainParticipantQos qos = factory->get_default_participant_qos();
  const bool has_participant_profile = factory->get_participant_qos_from_profile(
                                           kParticipantProfile, qos) == ReturnCode_t::RETCODE_OK;
  if (!options.name.empty()) qos.name(options.name);
  security_ = inspect_security(qos, qos_source_ + ": participant profile " + kParticipantProfile);
  ros2_ = ros2_mode(qos, qos_source_ + ": participant profile " + kParticipantProfile);
  if (ros2_) {
    log::info("ROS 2 mode: topics rt/teleop/..., types teleop_msgs::msg::dds_::*_ (docs/ros2.md)");
  }
  log::info("security: ", security_.description);
  if (!security_.secured &&
      (!security_.auth.empty() || !security_.access.empty() || !security_.crypto.empty())) {
    log::warn("security: only some DDS Security plugins are set; this participant is not secured");
  }
  warn_if_discovery_port_held(options.domain);
  peers_ = std::make_unique<PeerWatch>(ros2_);
  discovery_listener_ = std::make_unique<DiscoveryListener>(*peers_);
  // Discovery callbacks only: every endpoint status goes to the endpoint's own listener.
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(options.domain), qos,
                                             discovery_listener_.get(), fdds::StatusMask::none());
  if (participant_ == nullptr) {
    throw ResourceError("cannot create the DDS participant on domain " +
                        std::to_string(options.domain) +
                        (security_.auth.empty() && security_.access.empty()
                             ? std::string(" (check the participant profile)")
                             : " (check the security files of " + qos_source_ +
                                   ": a certificate, key or signed document that does not "
                                   "verify against its CA; Fast DDS logs the details above)"));
  }
  publisher_ = participant_->create_publisher(participant_->get_default_publisher_qos());
  subscriber_ = participant_->create_subscriber(participant_->get_default_subscriber_qos());
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    destroy();
    throw ResourceError("cannot create the DDS publisher or subscriber");
  }
  if (const std::string missing = missing_profiles(
          has_participant_profile, [this](const std::string& t) { return reader_qos(t); });
      !missing.empty()) {
    destroy();
    throw ConfigError(qos_source_, missing + " (" + kExpectedProfiles + ")");
  }
}

bool ros2_mode(const fdds::DomainParticipantQos& qos, const std::string& source) {
  const auto parse = [](std::string_view v) -> std::optional<bool> {
    if (v == "1" || v == "true" || v == "on") return true;
    if (v == "0" || v == "false" || v == "off") return false;
    return std::nullopt;
  };
  constexpr const char* kExpected = "1, true or on; 0, false or off";
  if (const char* env = std::getenv("TELEOP_ROS2"); env != nullptr) {
    if (const std::optional<bool> on = parse(env)) return *on;
    throw ConfigError("environment", "TELEOP_ROS2", env, kExpected);
  }
  for (const auto& p : qos.properties().properties()) {
    if (p.name() != "teleop.ros2") continue;
    if (const std::optional<bool> on = parse(p.value())) return *on;
    throw ConfigError(source, "teleop.ros2", p.value(), kExpected);
  }
  return false;
}

SecurityInfo inspect_security(const fdds::DomainParticipantQos& qos, const std::string& source) {
  SecurityInfo info;
  for (const auto& p : qos.properties().properties()) {
    const std::string& name = p.name();
    if (name.rfind("dds.sec.", 0) != 0) continue;
    if (name == "dds.sec.auth.plugin") info.auth = p.value();
    if (name == "dds.sec.access.plugin") info.access = p.value();
    if (name == "dds.sec.crypto.plugin") info.crypto = p.value();
    if (name == "dds.sec.auth.builtin.PKI-DH.identity_certificate") {
      info.identity_certificate = p.value();
    }
    // Files named by file:// URIs: Fast DDS would only say that the participant failed.
    constexpr std::string_view kFile = "file://";
    if (p.value().rfind(kFile, 0) == 0) {
      const std::string path = p.value().substr(kFile.size());
      std::FILE* f = std::fopen(path.c_str(), "r");
      if (f == nullptr) {
        throw ConfigError(source, name, p.value(),
                          std::string("a readable file (") + std::strerror(errno) + ")");
      }
      std::fclose(f);
    }
  }
  info.secured = !info.auth.empty() && !info.access.empty() && !info.crypto.empty();
  if (info.auth.empty() && info.access.empty() && info.crypto.empty()) {
    info.description = "off";
  } else {
    const auto or_none = [](const std::string& s) { return s.empty() ? std::string("none") : s; };
    info.description = "auth=" + or_none(info.auth) + ", access=" + or_none(info.access) +
                       ", crypto=" + or_none(info.crypto);
    if (!info.identity_certificate.empty()) {
      info.description += " (identity " + info.identity_certificate + ")";
    }
  }
  return info;
}

Participant::~Participant() { destroy(); }

void Participant::destroy() {
  if (participant_ == nullptr) return;
  participant_->set_listener(nullptr);
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  participant_ = nullptr;
}

fdds::Topic* Participant::topic(const std::string& name, fdds::TypeSupport type) {
  const std::lock_guard lock(mutex_);
  if (auto it = topics_.find(name); it != topics_.end()) return it->second;
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw ResourceError("cannot register type " + type.get_type_name());
  }
  fdds::Topic* topic =
      participant_->create_topic(name, type.get_type_name(), participant_->get_default_topic_qos());
  if (topic == nullptr) throw ResourceError("cannot create topic " + name);
  topics_.emplace(name, topic);
  return topic;
}

fdds::DataWriterQos Participant::writer_qos(const std::string& topic) const {
  fdds::DataWriterQos qos = publisher_->get_default_datawriter_qos();
  publisher_->get_datawriter_qos_from_profile(topic, qos);  // keeps the default if absent
  return qos;
}

fdds::DataReaderQos Participant::reader_qos(const std::string& topic) const {
  fdds::DataReaderQos qos = subscriber_->get_default_datareader_qos();
  subscriber_->get_datareader_qos_from_profile(topic, qos);
  return qos;
}

}  // namespace teleop::dds
