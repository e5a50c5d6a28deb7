// teleop-bench-rawpair: the smallest Fast DDS publisher/subscriber pair, the baseline of the
// floor's hop (deploy/bench.sh). Plain Fast DDS DDS-layer API, none of common/dds:
//   - the participant: Fast DDS's built-in default QoS (no XML profiles are read: neither
//     FASTRTPS_DEFAULT_PROFILES_FILE nor ./DEFAULT_FASTRTPS_PROFILES.xml), with, for
//     --transport shm or udp, that one transport instead of the built-in ones;
//   - one topic of teleop::HandCommand filled as the floor fills it (13 joints, the floor's
//     source name), so a sample serializes to the floor's size byte for byte;
//   - the writer and the reader: Fast DDS's default QoS except reliability (BEST_EFFORT;
//     --reliable: RELIABLE on both) and, with --transport shm or udp, data-sharing OFF as in
//     config/qos/*_only.xml (it would bypass the transport); history KEEP_LAST 1, no
//     deadline, no liveliness settings, no ownership;
//   - for bisecting the floor's gap to this pair, and only when asked: --deadline-ms (the
//     deadline on both), --liveliness-ms (AUTOMATIC liveliness with that lease on both, the
//     writer announcing at a quarter of it) and --nack-suppression-ms (the reliable writer's
//     nackSupressionDuration), the QoS the pipeline's files set; bench.sh never sets them;
//   - the reader: a DataReaderListener whose on_data_available takes the samples on Fast
//     DDS's receive thread and stamps them there; --waitset instead: a thread of this program
//     waits on a WaitSet for the reader's DATA_AVAILABLE and takes and stamps them (one more
//     thread hand-off, the other way a DDS application reads).
//   --role pub    publishes at --rate Hz, stamped with CLOCK_REALTIME (as teleop-bench-floor),
//                 once --wait-readers readers have matched
//   --role sub    receives and writes one CSV line per sample: seq,stamp_ns,recv_ns (the
//                 one-way latency of one hop, same host, same clock): teleop-bench-floor's CSV

#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include <cstdlib>
#include <memory>
#include <mutex>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <teleop/idl/teleopPubSubTypes.h>

#include "teleop/app/app.hpp"
#include "teleop/core/error.hpp"
#include "teleop/core/file.hpp"
#include "teleop/core/log.hpp"
#include "teleop/core/shutdown.hpp"
#include "teleop/core/time.hpp"

namespace teleop::bench {
namespace {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;

constexpr const char* kTopic = "teleop/bench/rawpair";

struct Options {
  std::string role;
  double rate_hz = 100.0;
  double duration_s = 5.0;
  int wait_readers = 1;
  std::string out;
  bool reliable = false;
  std::string transport = "default";  // default (Fast DDS's built-in ones), shm or udp
  std::string data_sharing;           // auto or off; empty: off with shm/udp, auto with default
  int domain = 0;
  double deadline_ms = 0;             // 0: none (Fast DDS's default, infinite)
  double liveliness_ms = 0;           // 0: Fast DDS's default (infinite lease)
  double nack_suppression_ms = 0;     // 0: Fast DDS's default (0)
  bool waitset = false;               // sub: a WaitSet thread takes, not the listener
};

/// A duration of `ms` milliseconds (Fast DDS's Duration_t takes seconds).
eprosima::fastrtps::Duration_t duration_ms(double ms) {
  return eprosima::fastrtps::Duration_t(static_cast<long double>(ms) / 1000.0L);
}

/// The bisecting options (all off by default) on a writer's or reader's QoS.
template <class Qos>
void apply_bisect(const Options& o, Qos& qos) {
  if (o.deadline_ms > 0) qos.deadline().period = duration_ms(o.deadline_ms);
  if (o.liveliness_ms > 0) {
    qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
    qos.liveliness().lease_duration = duration_ms(o.liveliness_ms);
    if constexpr (std::is_same_v<Qos, fdds::DataWriterQos>) {
      qos.liveliness().announcement_period = duration_ms(o.liveliness_ms / 4);
    }
  }
}

/// One participant, one topic, and the publisher and subscriber to hang endpoints on.
class RawParticipant {
 public:
  RawParticipant(const Options& o, const std::string& name) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    fdds::DomainParticipantQos qos = factory->get_default_participant_qos();
    qos.name(name);
    if (o.transport != "default") {
      qos.transport().use_builtin_transports = false;
      if (o.transport == "shm") {
        qos.transport().user_transports.push_back(
            std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
      } else {
        qos.transport().user_transports.push_back(
            std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
      }
    }
    participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(o.domain), qos);
    if (participant_ == nullptr) throw ResourceError("cannot create the DDS participant");
    fdds::TypeSupport type(new HandCommandPubSubType());
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw ResourceError("cannot register type " + type.get_type_name());
    }
    topic_ = participant_->create_topic(kTopic, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (topic_ == nullptr || publisher_ == nullptr || subscriber_ == nullptr) {
      destroy();
      throw ResourceError("cannot create the topic, publisher or subscriber");
    }
  }
  ~RawParticipant() { destroy(); }
  RawParticipant(const RawParticipant&) = delete;
  RawParticipant& operator=(const RawParticipant&) = delete;

  fdds::DataWriter* writer(const Options& o) {
    fdds::DataWriterQos qos = publisher_->get_default_datawriter_qos();
    qos.reliability().kind = o.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
    if (o.data_sharing == "off") qos.data_sharing().off();
    apply_bisect(o, qos);
    if (o.nack_suppression_ms > 0) {
      qos.reliable_writer_qos().times.nackSupressionDuration = duration_ms(o.nack_suppression_ms);
    }
    fdds::DataWriter* w = publisher_->create_datawriter(topic_, qos);
    if (w == nullptr) throw ResourceError("cannot create the DataWriter");
    return w;
  }
  fdds::DataReader* reader(const Options& o, fdds::DataReaderListener* listener) {
    fdds::DataReaderQos qos = subscriber_->get_default_datareader_qos();
    qos.reliability().kind = o.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
    if (o.data_sharing == "off") qos.data_sharing().off();
    apply_bisect(o, qos);
    fdds::DataReader* r = subscriber_->create_datareader(topic_, qos, listener);
    if (r == nullptr) throw ResourceError("cannot create the DataReader");
    return r;
  }

 private:
  void destroy() {
    if (participant_ == nullptr) return;
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    participant_ = nullptr;
  }
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Topic* topic_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
};

/// What the floor publishes (floor_bench.cpp's floor_sample), with the floor's source name.
HandCommand floor_sample(const std::string& source) {
  HandCommand c;
  c.header().source(source);
  c.mode(MODE_JOINT);
  c.joints(std::vector<double>(13, 0.1));
  return c;
}

int run_pub(const Options& o, const std::string& floor_name) {
  RawParticipant participant(o, floor_name);
  fdds::DataWriter* writer = participant.writer(o);
  const std::int64_t start = monotonic_ns();
  fdds::PublicationMatchedStatus status;
  while (writer->get_publication_matched_status(status) == ReturnCode_t::RETCODE_OK &&
         status.current_count < o.wait_readers) {
    if (monotonic_ns() - start >= 10 * kNsPerS || wait_for_shutdown(10 * kNsPerMs)) break;
  }
  log::info(status.current_count, " of ", o.wait_readers, " readers matched after ",
            static_cast<double>(monotonic_ns() - start) * 1e-9, " s");
  HandCommand sample = floor_sample(floor_name);
  HandCommandPubSubType type;
  log::info("sample: ", type.getSerializedSizeProvider(&sample)(), " bytes serialized; ",
            o.reliable ? "RELIABLE" : "BEST_EFFORT", ", transport ", o.transport,
            ", data-sharing ", o.data_sharing);
  RateTimer timer(o.rate_hz);
  const std::int64_t end = monotonic_ns() + static_cast<std::int64_t>(o.duration_s * 1e9);
  std::uint64_t seq = 0, failed = 0;
  while (!shutdown_requested() && monotonic_ns() < end) {
    timer.wait();
    const std::int64_t now = realtime_ns();
    sample.header().seq(seq++);
    sample.header().stamp_ns(now);
    sample.header().origin_stamp_ns(now);
    if (!writer->write(&sample)) ++failed;
  }
  log::info("published ", seq, " samples at ", o.rate_hz, " Hz (", failed, " refused)");
  return failed == 0 ? app::kExitOk : app::kExitFailure;
}

class StampingListener : public fdds::DataReaderListener {
 public:
  explicit StampingListener(std::size_t capacity) {
    rows_.reserve(capacity);
    seqs_.reserve(capacity);
  }
  void on_data_available(fdds::DataReader* reader) override { take_all(reader); }
  /// Takes and stamps every sample the reader holds (one thread at a time).
  void take_all(fdds::DataReader* reader) {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const std::int64_t now = realtime_ns();
      const std::lock_guard lock(mutex_);
      rows_.emplace_back(sample_.header().stamp_ns(), now);
      seqs_.push_back(sample_.header().seq());
    }
  }
  /// The rows so far; call once the reader is deleted.
  std::string csv() {
    const std::lock_guard lock(mutex_);
    std::string f = "seq,stamp_ns,recv_ns\n";
    for (std::size_t i = 0; i < rows_.size(); ++i) {
      f += std::to_string(seqs_[i]) + ',' + std::to_string(rows_[i].first) + ',' +
           std::to_string(rows_[i].second) + '\n';
    }
    return f;
  }
  std::size_t size() {
    const std::lock_guard lock(mutex_);
    return rows_.size();
  }

 private:
  std::mutex mutex_;
  std::vector<std::pair<std::int64_t, std::int64_t>> rows_;
  std::vector<std::uint64_t> seqs_;
  HandCommand sample_;  // reused: one thread takes (the listener's or the WaitSet's)
};

int run_sub(const Options& o, const std::string& name) {
  StampingListener listener(static_cast<std::size_t>(o.rate_hz * o.duration_s * 1.2) + 16);
  {
    RawParticipant participant(o, name);
    fdds::DataReader* reader = participant.reader(o, o.waitset ? nullptr : &listener);
    const std::int64_t end = monotonic_ns() + static_cast<std::int64_t>(o.duration_s * 1e9);
    if (o.waitset) {
      fdds::StatusCondition& condition = reader->get_statuscondition();
      condition.set_enabled_statuses(fdds::StatusMask::data_available());
      fdds::WaitSet waitset;
      waitset.attach_condition(condition);
      fdds::ConditionSeq active;
      while (!shutdown_requested() && monotonic_ns() < end) {
        if (waitset.wait(active, duration_ms(50)) == ReturnCode_t::RETCODE_OK) {
          listener.take_all(reader);
        }
      }
      waitset.detach_condition(condition);
    } else {
      while (!shutdown_requested() && monotonic_ns() < end) (void)wait_for_shutdown(50 * kNsPerMs);
      reader->set_listener(nullptr);
    }
  }  // the participant and its entities are gone: no more callbacks
  write_file_atomic(o.out, listener.csv());
  log::info("received ", listener.size(), " samples (", o.reliable ? "RELIABLE" : "BEST_EFFORT",
            ", transport ", o.transport, ", data-sharing ", o.data_sharing,
            o.waitset ? ", WaitSet" : ", listener", "); ", o.out);
  return app::kExitOk;
}

}  // namespace
}  // namespace teleop::bench

int main(int argc, char** argv) {
  using namespace teleop;
  using namespace teleop::bench;
  // Fast DDS's built-in defaults only: no XML profiles from the environment or the folder.
  unsetenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  setenv("SKIP_DEFAULT_XML_FILE", "1", 1);
  CLI::App cli{"teleop-bench-rawpair: one hop of the smallest Fast DDS pair (default QoS, "
               "best-effort or --reliable), the floor's CSV"};
  app::CommonOptions common;
  Options o;
  cli.add_option("--role", o.role, "pub or sub")->required()->check(CLI::IsMember({"pub", "sub"}));
  cli.add_option("--rate", o.rate_hz, "samples per second")->check(CLI::Range(1.0, 10000.0));
  cli.add_option("--duration", o.duration_s, "seconds to publish or listen")
      ->check(CLI::Range(0.1, 3600.0));
  cli.add_option("--wait-readers", o.wait_readers, "pub: readers to wait for (at most 10 s)")
      ->check(CLI::Range(0, 16));
  cli.add_option("--out", o.out, "sub: the CSV to write");
  cli.add_flag("--reliable", o.reliable, "RELIABLE writer and reader (default: BEST_EFFORT)");
  cli.add_option("--transport", o.transport,
                 "default (Fast DDS's built-in transports), shm or udp (that one only)")
      ->check(CLI::IsMember({"default", "shm", "udp"}));
  cli.add_option("--data-sharing", o.data_sharing,
                 "auto (Fast DDS's default) or off (default: off with --transport shm or udp, "
                 "as config/qos/*_only.xml; auto with --transport default)")
      ->check(CLI::IsMember({"auto", "off"}));
  cli.add_option("--deadline-ms", o.deadline_ms,
                 "bisecting: this deadline on writer and reader (default: none)")
      ->check(CLI::Range(0.1, 10000.0));
  cli.add_option("--liveliness-ms", o.liveliness_ms,
                 "bisecting: AUTOMATIC liveliness with this lease on both (default: Fast DDS's)")
      ->check(CLI::Range(1.0, 100000.0));
  cli.add_option("--nack-suppression-ms", o.nack_suppression_ms,
                 "bisecting: the reliable writer's nackSupressionDuration (default: 0)")
      ->check(CLI::Range(0.1, 1000.0));
  cli.add_flag("--waitset", o.waitset,
               "sub: take samples on a WaitSet thread instead of the listener (default: listener)");
  cli.add_option("--domain", common.domain, "DDS domain id")->default_val(0)->check(CLI::Range(0, 232));
  cli.add_flag("--verbose", common.verbose, "log debug messages");
  return app::run(cli, argc, argv, "bench-rawpair", common, [&] {
    if (o.role == "sub" && o.out.empty()) {
      throw ConfigError("command line", "--out", "", "a CSV path (--role sub)");
    }
    if (o.data_sharing.empty()) o.data_sharing = o.transport == "default" ? "auto" : "off";
    o.domain = common.domain;
    // The floor's source name: the same serialized size as the floor's samples.
    const std::string floor_name = app::instance_name(common, "bench-floor");
    return o.role == "pub" ? run_pub(o, floor_name) : run_sub(o, floor_name);
  });
}
