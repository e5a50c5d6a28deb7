#include "teleop/session/mcap_session.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "check.hpp"
#include "teleop/core/error.hpp"
#include "teleop/core/log.hpp"
#include "teleop/core/time.hpp"
#include "teleop/mcap/mcap.hpp"

namespace teleop::session {
namespace {

namespace fs = std::filesystem;
using eprosima::fastrtps::rtps::SerializedPayload_t;

constexpr const char* kStartMetadata = "teleop-session";
constexpr const char* kEndMetadata = "teleop-session-end";

std::uint64_t unsigned_ns(std::int64_t ns) { return ns < 0 ? 0 : static_cast<std::uint64_t>(ns); }

/// The sample's bytes as Fast DDS puts them on the wire: its PubSubType's serialize.
template <typename PubSubType, typename Sample>
bool serialize(const Sample& s, std::string& out) {
  PubSubType type;
  auto* data = const_cast<Sample*>(&s);  // the type support's interface takes void*
  SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
  if (!type.serialize(data, &payload)) return false;
  out.assign(reinterpret_cast<const char*>(payload.data), payload.length);
  return true;
}

/// The sample in `data` (CDR with its encapsulation header); false when it is not one.
template <typename PubSubType>
bool deserialize(std::string_view data, typename PubSubType::type& out) {
  if (data.size() < 4 || data.size() > std::numeric_limits<std::uint32_t>::max()) return false;
  PubSubType type;
  SerializedPayload_t payload(static_cast<std::uint32_t>(data.size()));
  std::memcpy(payload.data, data.data(), data.size());
  payload.length = static_cast<std::uint32_t>(data.size());
  try {
    return type.deserialize(&payload, &out);
  } catch (const std::exception&) {
    return false;
  }
}

std::string value_of(const mcap::KeyValues& kv, const std::string& key) {
  for (const auto& [k, v] : kv) {
    if (k == key) return v;
  }
  return {};
}

}  // namespace

struct McapSessionWriter::Topic {
  std::uint16_t channel = 0;
  TopicSummary summary;
  detail::SeqCounter counter;
  std::string bytes;  // the last sample's, reused
};

McapSessionWriter::McapSessionWriter(std::string path, RecordingInfo recording)
    : path_(std::move(path)), info_(std::move(recording)), start_ns_(realtime_ns()) {
  if (info_.topics.empty()) throw Error(path_ + ": no topics to record");
  std::error_code ec;
  if (fs::exists(path_, ec)) throw Error(path_ + ": exists; choose a new file name");
  writer_ = std::make_unique<mcap::Writer>(
      path_, mcap::WriterOptions{"teleop-dds " + info_.teleop_version, "", 1 << 20, true});
  writer_->add_metadata(kStartMetadata, {{"format", "teleop-session"},
                                         {"version", std::to_string(kFormatVersion)},
                                         {"start_ns", std::to_string(start_ns_)},
                                         {"host", info_.host},
                                         {"domain", std::to_string(info_.domain)},
                                         {"qos", info_.qos},
                                         {"teleop_version", info_.teleop_version}});
  for (TopicId id : info_.topics) {
    auto t = std::make_unique<Topic>();
    t->summary.id = id;
    const std::uint16_t schema =
        writer_->add_schema(info(id).type, "omgidl", std::string(idl_text()));
    t->channel = writer_->add_channel(schema, info(id).topic, "cdr");
    topics_[static_cast<std::size_t>(id)] = std::move(t);
  }
  writer_->flush();
}

McapSessionWriter::~McapSessionWriter() {
  try {
    finish();
  } catch (const std::exception& e) {
    // After a failed flush() (a full disk) the caller reported that error; this is its echo.
    if (!failed_) log::error(e.what());
  }
}

template <typename PubSubType, typename Sample>
void McapSessionWriter::add_sample(TopicId id, const Sample& s, std::int64_t recv_ns) {
  Topic* t = topics_[static_cast<std::size_t>(id)].get();
  if (t == nullptr) return;  // not a recorded topic
  const std::lock_guard lock(mutex_);
  if (finished_) return;
  if (error_) return;  // flush() reports it
  // On a reader's thread: an error is kept for flush() to throw, never thrown into Fast DDS.
  if (!serialize<PubSubType>(s, t->bytes)) {
    error_ = path_ + ": cannot serialize a " + info(id).type + " sample";
    return;
  }
  try {
    writer_->write(t->channel, static_cast<std::uint32_t>(s.header().seq()), unsigned_ns(recv_ns),
                   unsigned_ns(s.header().stamp_ns()), t->bytes);
  } catch (const Error& e) {
    error_ = e.what();
    return;
  }
  (void)t->counter.count(t->summary, s.header().source().to_string(), s.header().seq(), recv_ns);
}

void McapSessionWriter::add(const GloveSample& s, std::int64_t t) {
  add_sample<GloveSamplePubSubType>(TopicId::kGlove, s, t);
}
void McapSessionWriter::add(const WristPose& s, std::int64_t t) {
  add_sample<WristPosePubSubType>(TopicId::kWrist, s, t);
}
void McapSessionWriter::add(const HandCommand& s, std::int64_t t) {
  add_sample<HandCommandPubSubType>(TopicId::kHandCommand, s, t);
}
void McapSessionWriter::add(const ArmCommand& s, std::int64_t t) {
  add_sample<ArmCommandPubSubType>(TopicId::kArmCommand, s, t);
}
void McapSessionWriter::add(const HandState& s, std::int64_t t) {
  add_sample<HandStatePubSubType>(TopicId::kHandState, s, t);
}
void McapSessionWriter::add(const ArmState& s, std::int64_t t) {
  add_sample<ArmStatePubSubType>(TopicId::kArmState, s, t);
}

void McapSessionWriter::flush() {
  try {
    {
      const std::lock_guard lock(mutex_);
      if (finished_) return;
      if (error_) throw Error(*error_);
      writer_->write_pending();
    }
    writer_->sync();  // outside the lock: readers keep adding samples meanwhile
  } catch (const Error&) {
    failed_ = true;
    throw;
  }
}

std::vector<TopicSummary> McapSessionWriter::finish() {
  const std::lock_guard finish_lock(finish_mutex_);
  {
    const std::lock_guard lock(mutex_);
    if (!finished_) {
      finished_ = true;
      const std::int64_t end_ns = realtime_ns();
      mcap::KeyValues end{
          {"duration_s", std::to_string(static_cast<double>(end_ns - start_ns_) * 1e-9)}};
      for (const auto& t : topics_) {
        if (t)
          end.emplace_back(std::string(info(t->summary.id).topic) + " samples",
                           std::to_string(t->summary.samples));
      }
      writer_->add_metadata(kEndMetadata, std::move(end));
      writer_->close();
      if (error_) throw Error(*error_);
    }
  }
  return summary();
}

std::vector<TopicSummary> McapSessionWriter::summary() const {
  const std::lock_guard lock(mutex_);
  std::vector<TopicSummary> out;
  for (const auto& t : topics_) {
    if (t) out.push_back(t->summary);
  }
  return out;
}

// ---- Reading ----

std::optional<std::string> mcap_file(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    const std::string file = path + "/" + kMcapFile;
    if (fs::exists(path + "/manifest.yaml", ec) || !fs::exists(file, ec)) return std::nullopt;
    return file;
  }
  if (mcap::has_magic(path)) return path;
  return std::nullopt;
}

namespace {

/// Every message of an MCAP session, decoded per topic, with the manifest its metadata make.
struct McapSession {
  std::string file;
  std::optional<Manifest> manifest;
  mcap::ReadReport report;
  std::vector<RecordedGlove> gloves;
  std::vector<RecordedWrist> wrists;
  std::array<std::vector<RecordedHeader>, kTopicCount> others;  // the other topics' headers
  std::array<bool, kTopicCount> present{};                      // a channel of the topic
  std::uint64_t foreign = 0;  // messages on topics that are not the project's
};

RecordedHeader header_of(const Header& h, const mcap::MessageView& m, const std::string& file) {
  if (m.log_time > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
    throw InputError(
        file, m.index,
        "log_time " + std::to_string(m.log_time) + " is past the largest 64-bit signed ns");
  }
  RecordedHeader r;
  r.recv_ns = static_cast<std::int64_t>(m.log_time);
  r.seq = h.seq();
  r.stamp_ns = h.stamp_ns();
  r.origin_stamp_ns = h.origin_stamp_ns();
  r.source = h.source().to_string();
  r.line = static_cast<std::size_t>(m.index);
  return r;
}

template <typename PubSubType>
typename PubSubType::type decode(const mcap::MessageView& m, const std::string& file) {
  typename PubSubType::type s;
  if (!deserialize<PubSubType>(m.data, s)) {
    throw InputError(file, m.index,
                     "the message on " + m.channel->topic + " (in the record at offset " +
                         std::to_string(m.record_offset) + ") is not a CDR " +
                         (m.schema ? m.schema->name : "sample") + " (" +
                         std::to_string(m.data.size()) + " bytes)");
  }
  return s;
}

std::optional<Manifest> manifest_of(const std::string& file, const mcap::ReadReport& r) {
  const mcap::Metadata* start = nullptr;
  const mcap::Metadata* end = nullptr;
  for (const mcap::Metadata& m : r.metadata) {
    if (m.name == kStartMetadata && start == nullptr) start = &m;
    if (m.name == kEndMetadata && end == nullptr) end = &m;
  }
  if (start == nullptr) return std::nullopt;  // not the project's recorder: its own span
  Manifest manifest;
  manifest.path = file;
  const std::string version = value_of(start->values, "version");
  if (version != std::to_string(kFormatVersion)) {
    throw InputError(file, 1,
                     "metadata " + std::string(kStartMetadata) + ": version: got '" + version +
                         "', expected " + std::to_string(kFormatVersion));
  }
  const std::string start_ns = value_of(start->values, "start_ns");
  const auto parsed =
      std::from_chars(start_ns.data(), start_ns.data() + start_ns.size(), manifest.start_ns);
  if (parsed.ec != std::errc() || parsed.ptr != start_ns.data() + start_ns.size()) {
    throw InputError(file, 1,
                     "metadata " + std::string(kStartMetadata) + ": start_ns: got '" + start_ns +
                         "', expected an integer of ns");
  }
  manifest.status = r.complete && end != nullptr ? "complete" : "recording";
  if (manifest.status == "complete") {
    const std::string d = value_of(end->values, "duration_s");
    double duration = 0;
    const auto p = std::from_chars(d.data(), d.data() + d.size(), duration);
    if (p.ec != std::errc() || p.ptr != d.data() + d.size() ||
        !(duration >= 0 && duration <= 1e9)) {
      throw InputError(file, 1,
                       "metadata " + std::string(kEndMetadata) + ": duration_s: got '" + d +
                           "', expected a number of s in [0, 1e9]");
    }
    std::int64_t end_ns = 0;
    if (__builtin_add_overflow(manifest.start_ns, static_cast<std::int64_t>(duration * 1e9),
                               &end_ns)) {
      throw InputError(file, 1, "start_ns + duration_s passes the largest 64-bit integer of ns");
    }
    manifest.end_ns = end_ns;
  }
  return manifest;
}

McapSession read_session(const std::string& file) {
  McapSession s;
  s.file = file;
  s.report = mcap::read(file, [&](const mcap::MessageView& m) {
    const std::optional<TopicId> id = topic_from_name(m.channel->topic);
    if (!id || m.channel->topic != info(*id).topic) {
      ++s.foreign;
      return;
    }
    if (m.channel->message_encoding != "cdr" || m.schema == nullptr ||
        m.schema->name != info(*id).type) {
      throw InputError(file, m.index,
                       m.channel->topic + ": message encoding '" + m.channel->message_encoding +
                           "', schema '" + (m.schema ? m.schema->name : "") +
                           "', expected cdr and " + info(*id).type);
    }
    s.present[static_cast<std::size_t>(*id)] = true;
    switch (*id) {
      case TopicId::kGlove: {
        const GloveSample g = decode<GloveSamplePubSubType>(m, file);
        RecordedGlove r;
        r.header = header_of(g.header(), m, file);
        if (g.model() != GLOVE_CYBERGLOVE_RAW22 && g.model() != GLOVE_JOINT_ANGLES20 &&
            g.model() != GLOVE_CYBERGLOVE_RAW18) {
          throw InputError(file, m.index,
                           "glove model " + std::to_string(static_cast<int>(g.model())) +
                               ", expected cyberglove_raw22, joint_angles20 or cyberglove_raw18");
        }
        if (!s.gloves.empty() && g.model() != s.gloves.front().model) {
          throw InputError(file, m.index,
                           std::string("glove model ") + glove_model_name(g.model()) +
                               ", expected " + glove_model_name(s.gloves.front().model) +
                               " as in message " + std::to_string(s.gloves.front().header.line) +
                               " (one session holds one glove model)");
        }
        r.model = g.model();
        r.performed = g.performed();
        r.values.assign(g.values().begin(), g.values().end());
        s.gloves.push_back(std::move(r));
        return;
      }
      case TopicId::kWrist: {
        const WristPose w = decode<WristPosePubSubType>(m, file);
        RecordedWrist r;
        r.header = header_of(w.header(), m, file);
        const auto& p = w.pose();
        r.position = {p.position().x(), p.position().y(), p.position().z()};
        r.orientation = {p.orientation().w(), p.orientation().x(), p.orientation().y(),
                         p.orientation().z()};
        for (double v : r.position) {
          if (!std::isfinite(v)) throw InputError(file, m.index, "wrist position is not finite");
        }
        const auto& q = r.orientation;
        const double norm = std::hypot(std::hypot(q[0], q[1]), std::hypot(q[2], q[3]));
        if (!(std::abs(norm - 1.0) <= csv::kUnitQuaternionTolerance)) {
          throw InputError(file, m.index,
                           "the wrist quaternion is not unit: norm " + std::to_string(norm) +
                               ", expected 1 within 0.001");
        }
        r.deadman = w.deadman();
        s.wrists.push_back(r);
        return;
      }
      case TopicId::kHandCommand:
        s.others[2].push_back(header_of(decode<HandCommandPubSubType>(m, file).header(), m, file));
        return;
      case TopicId::kArmCommand:
        s.others[3].push_back(header_of(decode<ArmCommandPubSubType>(m, file).header(), m, file));
        return;
      case TopicId::kHandState:
        s.others[4].push_back(header_of(decode<HandStatePubSubType>(m, file).header(), m, file));
        return;
      case TopicId::kArmState:
        s.others[5].push_back(header_of(decode<ArmStatePubSubType>(m, file).header(), m, file));
        return;
    }
  });
  for (const auto& [id, channel] : s.report.channels) {
    const std::optional<TopicId> t = topic_from_name(channel.topic);
    if (t && channel.topic == info(*t).topic) s.present[static_cast<std::size_t>(*t)] = true;
  }
  s.manifest = manifest_of(file, s.report);
  return s;
}

template <typename Sample>
Recording<Sample> checked(const McapSession& s, TopicId id, std::vector<Sample> samples) {
  Recording<Sample> rec;
  rec.path = s.file;
  rec.samples = std::move(samples);
  rec.summary.id = id;
  detail::Anomalies anomalies(s.file);
  std::vector<RecordedHeader*> headers;
  headers.reserve(rec.samples.size());
  for (Sample& x : rec.samples) {
    if constexpr (std::is_same_v<Sample, RecordedHeader>) {
      headers.push_back(&x);
    } else {
      headers.push_back(&x.header);
    }
  }
  detail::check_timeline(s.file, s.manifest, headers, rec.summary, anomalies);
  rec.warnings = anomalies.finish();
  if (s.report.cut) rec.warnings.push_back(*s.report.cut);
  return rec;
}

}  // namespace

Recording<RecordedGlove> load_glove_mcap(const std::string& file) {
  McapSession s = read_session(file);
  auto gloves = std::move(s.gloves);
  Recording<RecordedGlove> rec = checked(s, TopicId::kGlove, std::move(gloves));
  detail::check_glove_values(rec);
  return rec;
}

Recording<RecordedWrist> load_wrist_mcap(const std::string& file) {
  McapSession s = read_session(file);
  auto wrists = std::move(s.wrists);
  Recording<RecordedWrist> rec = checked(s, TopicId::kWrist, std::move(wrists));
  detail::check_wrist_values(rec);
  return rec;
}

SessionReport inspect_mcap(const std::string& file) {
  McapSession s = read_session(file);
  SessionReport report;
  // The project's recorder finished only if its closing metadata is there: a killed
  // recording copied by --reindex is a closed, indexed file without it. A file of another
  // writer (no start metadata) is complete when it is closed.
  const bool finished = s.manifest ? s.manifest->status == "complete" : s.report.complete;
  report.status = finished ? "complete" : "recording";
  if (!s.report.complete) {
    report.warnings.push_back(file + ": not closed (the recorder did not finish: killed?); " +
                              "it holds every message up to its last flush");
  } else if (!finished) {
    report.warnings.push_back(file + ": closed and indexed, but without the recorder's " +
                              std::string(kEndMetadata) +
                              " metadata (the recorder did not finish: a --reindex copy of a " +
                              "killed recording?); it holds every message up to that " +
                              "recording's last flush");
  }
  if (s.foreign > 0) {
    report.warnings.push_back(file + ": " + std::to_string(s.foreign) +
                              " messages on topics that are not teleop/*, not checked");
  }
  const auto add = [&](auto rec) {
    report.topics.push_back(rec.summary);
    for (auto& w : rec.warnings) {
      if (!s.report.cut || w != *s.report.cut) report.warnings.push_back(std::move(w));
    }
  };
  for (const TopicInfo& t : kTopics) {
    const auto i = static_cast<std::size_t>(t.id);
    if (!s.present[i]) continue;
    if (t.id == TopicId::kGlove) {
      Recording<RecordedGlove> rec = checked(s, t.id, std::move(s.gloves));
      detail::check_glove_values(rec);
      detail::refuse_refused_gloves(rec);
      add(std::move(rec));
    } else if (t.id == TopicId::kWrist) {
      Recording<RecordedWrist> rec = checked(s, t.id, std::move(s.wrists));
      detail::check_wrist_values(rec);
      detail::refuse_refused_wrists(rec);
      add(std::move(rec));
    } else {
      add(checked(s, t.id, std::move(s.others[i])));
    }
  }
  if (s.report.cut) report.warnings.push_back(*s.report.cut);
  return report;
}

}  // namespace teleop::session
