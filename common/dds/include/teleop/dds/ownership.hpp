#pragma once
// Which writer a reader follows, and the other writers it ignores.
//
// The command topics have EXCLUSIVE ownership in every QoS file (docs/qos.md): Fast DDS
// delivers only the samples of the owner, the highest-strength writer that is alive and not
// past its deadline (equal strengths: the lowest GUID). A WriterFollower watches what the
// reader is given: the writer of each delivered sample and the matched writers, so that a
// component can report whom it obeys, that others are being ignored, and every hand-over.
//
// On a command topic it also arbitrates (confirm_ns > 0): a sample of a writer other than the
// followed one is held back until that writer has been the only one delivered for confirm_ns.
// Fast DDS drops the owner at its first missed deadline even when every writer paused (the
// operator's glove stalled): the first sample after the pause, of whichever writer, would
// take over, and the owner's next one take back, one command of the other source applied in
// between. Held back, that sample is never applied. A SHARED profile gets the same rule: the
// first writer is followed until it has been silent for confirm_ns while another published.

#include <array>
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace teleop::dds {

/// A DDS writer's GUID: 12 bytes of participant prefix, 4 of entity id.
using WriterId = std::array<std::uint8_t, 16>;

/// "01.0f.4a.…|0.0.1.3", the way Fast DDS prints a GUID; "none" for all zeros.
std::string to_string(const WriterId& id);

/// What a reader follows, at one moment.
struct FollowedWriter {
  std::string writer;           // GUID of the writer of the last delivered sample; "" before any
  std::string source;           // header.source of that sample
  int writers = 0;              // writers matched on the topic now
  std::uint64_t handovers = 0;  // changes of the delivered samples' writer (the first is none)
  std::uint64_t held_back = 0;  // samples of other writers not delivered (arbitration)
  std::vector<std::string> others;  // GUIDs of the matched writers not followed
};

/// Thread-safe: matched() runs on a Fast DDS thread, delivered() on the component's.
class WriterFollower {
 public:
  /// `topic` names the log lines; `exclusive`: the reader's ownership QoS is EXCLUSIVE;
  /// `confirm_ns` > 0: arbitrate, a new writer is followed once it has been the only one
  /// delivered for that long; 0: follow whatever is delivered.
  WriterFollower(std::string topic, bool exclusive, std::int64_t confirm_ns = 0);

  /// A writer matched (`added`) or unmatched. Logs one line when more than one writer is
  /// matched, or when that ends.
  void matched(const WriterId& writer, bool added);
  /// A sample of `writer` with header.source `source` arrives at `now_ns` (CLOCK_MONOTONIC):
  /// true to give it to the component, false to hold it back (arbitration). Logs the first
  /// writer followed and every hand-over to another one.
  [[nodiscard]] bool delivered(const WriterId& writer, std::string_view source,
                               std::int64_t now_ns);

  [[nodiscard]] FollowedWriter snapshot() const;
  [[nodiscard]] bool exclusive() const { return exclusive_; }
  /// The rule a hand-over follows, as logged.
  [[nodiscard]] const std::string& rule() const { return rule_; }

 private:
  std::string make_rule() const;
  void log_others_locked(const char* what) const;

  const std::string topic_;
  const bool exclusive_;
  const std::int64_t confirm_ns_;
  const std::string rule_;
  mutable std::mutex mutex_;
  std::vector<WriterId> matched_;  // in match order
  WriterId followed_{};
  bool following_ = false;
  bool followed_left_ = false;  // the followed writer was unmatched
  std::string source_;
  std::uint64_t handovers_ = 0;
  std::uint64_t held_back_ = 0;
  WriterId candidate_{};  // the other writer whose samples are held back
  bool has_candidate_ = false;
  std::int64_t candidate_since_ns_ = 0;  // its first held-back sample since the followed one's last
};

}  // namespace teleop::dds
