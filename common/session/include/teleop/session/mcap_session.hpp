#pragma once
// A session as one MCAP file (docs/foxglove.md): what teleop-record --format mcap writes and
// what the replays and --inspect read, so that a lab opens its sessions in Foxglove.
//
//   one channel per recorded topic (its DDS name, "teleop/glove"), message encoding "cdr":
//     each sample's bytes as Fast DDS serializes it (the generated PubSubType's serialize,
//     encapsulation header included), log_time = the recorder's receive time, publish_time =
//     the sample's header.stamp_ns, sequence = header.seq (its low 32 bits), all in ns;
//   one schema per type, encoding "omgidl", name the IDL type ("teleop::GloveSample"), data
//     the project's idl/teleop.idl as built in;
//   a Metadata record "teleop-session" (host, domain, QoS, version, start_ns) at the start, and
//     "teleop-session-end" (duration_s) at a clean stop, before the file's summary.
//
// Crash safety is the MCAP writer's (teleop/mcap/mcap.hpp): chunks written whole once a second
// (flush()) and fdatasync'd, so a recorder killed at any moment leaves a file that reads up to
// its last flush.

#include <array>
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "teleop/session/session.hpp"

namespace teleop::mcap {
class Writer;
}

namespace teleop::session {

/// The file name teleop-record gives a session's MCAP file in a session folder.
inline constexpr const char* kMcapFile = "session.mcap";

/// idl/teleop.idl as it was built in: every omgidl schema's text.
std::string_view idl_text();

/// Writes a session as an MCAP file. Thread-safe: samples may arrive from several reader
/// threads; the disk sync of flush() is made without blocking them.
class McapSessionWriter final : public SessionSink {
 public:
  /// Creates the file `path` (which must not exist) with the schemas and channels of
  /// `recording.topics`. @throws teleop::Error naming the path.
  McapSessionWriter(std::string path, RecordingInfo recording);
  /// Finishes the file if finish() was not called (errors are logged, not thrown).
  ~McapSessionWriter() override;
  McapSessionWriter(const McapSessionWriter&) = delete;
  McapSessionWriter& operator=(const McapSessionWriter&) = delete;

  /// Appends one sample received at `recv_ns` (CLOCK_REALTIME ns): it reaches the file at the
  /// next flush (or once its chunk holds 1 MiB). @throws teleop::Error on a write error.
  void add(const GloveSample& s, std::int64_t recv_ns) override;
  void add(const WristPose& s, std::int64_t recv_ns) override;
  void add(const HandCommand& s, std::int64_t recv_ns) override;
  void add(const ArmCommand& s, std::int64_t recv_ns) override;
  void add(const HandState& s, std::int64_t recv_ns) override;
  void add(const ArmState& s, std::int64_t recv_ns) override;

  /// Writes the open chunk and syncs the file. @throws teleop::Error on a write error.
  void flush() override;
  /// Flushes and closes the file with its summary and index. Idempotent.
  std::vector<TopicSummary> finish() override;
  std::vector<TopicSummary> summary() const override;
  const std::string& path() const { return path_; }
  const std::string& location() const override { return path_; }

 private:
  template <typename PubSubType, typename Sample>
  void add_sample(TopicId id, const Sample& s, std::int64_t recv_ns);

  std::string path_;
  RecordingInfo info_;
  std::int64_t start_ns_;
  mutable std::mutex mutex_;  // guards everything below
  std::mutex finish_mutex_;
  std::unique_ptr<mcap::Writer> writer_;
  bool finished_ = false;
  std::optional<std::string> error_;  // a write error on a reader's thread, for flush()
  std::atomic<bool> failed_{false};   // flush() threw: the caller has the error to report
  struct Topic;
  std::array<std::unique_ptr<Topic>, kTopicCount> topics_;
};

/// The MCAP file `path` stands for: `path` itself when it is an MCAP file (it starts with the
/// MCAP magic), PATH/session.mcap when `path` is a folder holding one and no manifest.yaml;
/// otherwise nothing (a CSV session).
std::optional<std::string> mcap_file(const std::string& path);

/// The glove (wrist) samples of an MCAP session, checked as a CSV session's are (docs/session.md,
/// "What a reader checks"); LINE in its messages is the message's number in the file, from 1.
/// A file cut short is read up to its last whole record, the cut reported in the warnings.
/// @throws teleop::Error "FILE: ..." on what no recorder writes.
Recording<RecordedGlove> load_glove_mcap(const std::string& file);
Recording<RecordedWrist> load_wrist_mcap(const std::string& file);
/// Checks every message of an MCAP session as inspect() checks a folder.
SessionReport inspect_mcap(const std::string& file);

}  // namespace teleop::session
