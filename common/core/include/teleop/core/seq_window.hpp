#pragma once
// Whether a sequence number of one stream is seen for the first time, in bounded memory: the
// monitor counts each applied command once, at the first state that carries it, over hours.
//
// The stream's numbers rise (a server applies commands in their order), may arrive out of
// order by up to kWindow numbers, and start again from a small number when the publisher of
// the commands restarts. SeqWindow remembers the newest number and which of the kWindow
// numbers below it were seen (a ring of bits), and the origin stamp of the newest:
//   - newer than the newest (and not of an older origin): first seen (the window slides);
//   - within the window: first seen unless its bit is set;
//   - at or below the newest with an origin stamp newer than the newest's: the stream
//     started again (the commands' publisher restarted): first seen, the window restarts;
//   - older than the window, or newer than the newest with an older origin stamp (a late
//     state of the stream before a restart): not counted, too_old() counts it.
// Exact under those assumptions (origin stamps rise with the numbers of one stream; a step
// back of the clock that made them would hold counting until they pass the newest again);
// memory is fixed (kWindow bits). Not thread-safe.

#include <array>
#include <cstddef>
#include <cstdint>

namespace teleop {

class SeqWindow {
 public:
  static constexpr std::size_t kWindow = 4096;  // numbers; 4 s of commands at 1 kHz

  /// True the first time `seq` is seen. `origin_ns` orders restarts (any monotone stamp of
  /// what the number names, e.g. the command's origin_stamp_ns).
  [[nodiscard]] bool first_seen(std::uint64_t seq, std::int64_t origin_ns);
  std::uint64_t too_old() const { return too_old_; }
  std::uint64_t restarts() const { return restarts_; }

 private:
  void restart(std::uint64_t seq, std::int64_t origin_ns);
  bool test_and_set(std::uint64_t seq);
  void clear(std::uint64_t seq);

  std::array<std::uint64_t, kWindow / 64> bits_{};
  bool started_ = false;
  std::uint64_t newest_ = 0;
  std::int64_t newest_origin_ns_ = 0;
  std::uint64_t too_old_ = 0, restarts_ = 0;
};

}  // namespace teleop
