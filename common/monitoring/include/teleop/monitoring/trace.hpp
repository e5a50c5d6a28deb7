#pragma once
// teleop-monitor --trace FILE: the hand's joints commanded and measured and the arm's target
// and flange positions as CSV (LiveState::trace_header() and trace_row()), a row every
// period on a thread of its own, into FILE.partial; finish() puts it in place as
// FILE with the project's atomic replace (fsync, rename, fsync of the folder:
// teleop/core/file.hpp). So FILE is never half-written: a monitor killed meanwhile leaves
// FILE as it was (absent, or the last run's whole trace) and its rows so far in FILE.partial,
// also after a power cut. Bounded: at most max_rows rows (an hour at 20 Hz), then it stops
// writing and says so once.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>

#include "teleop/monitoring/live_state.hpp"

namespace teleop::monitoring {

struct TraceOptions {
  std::chrono::milliseconds period{50};  // a row this often (20 Hz)
  std::uint64_t max_rows = 20 * 3600;    // an hour of rows at 20 Hz
};

class TraceWriter {
 public:
  /// Opens `path`.partial (truncated) and starts writing rows of `live`, whose t_s counts
  /// from `start_mono_ns` (CLOCK_MONOTONIC). `live` must outlive this writer.
  /// @throws ConfigError naming `path`.partial when it cannot be opened.
  TraceWriter(std::string path, const LiveState& live, std::int64_t start_mono_ns,
              TraceOptions options = {});
  /// Stops the thread; the file stays FILE.partial unless finish() was called.
  ~TraceWriter();
  TraceWriter(const TraceWriter&) = delete;
  TraceWriter& operator=(const TraceWriter&) = delete;

  /// Throws the ConfigError the constructor would, before anything starts: `path`.partial
  /// cannot be opened for writing.
  static void check_writable(const std::string& path);

  /// Stops the thread, closes the file and puts it in place as `path`.
  /// @throws teleop::Error when writing or replacing failed (`path` is left as it was).
  void finish();
  /// Rows written so far (not counting the header).
  std::uint64_t rows() const;

 private:
  void stop();
  void loop();

  std::string path_, partial_;
  const LiveState& live_;
  std::int64_t start_mono_ns_;
  TraceOptions options_;
  std::ofstream out_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::uint64_t rows_ = 0;
  std::thread thread_;  // last: started when everything above is
};

}  // namespace teleop::monitoring
