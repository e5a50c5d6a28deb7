#pragma once
// The delay line of a reader: holds every sample in flight, in arrival order, and hands
// each to the component when its DelaySchedule says it is due, from a thread of its own.

#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "teleop/core/histogram.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/delay.hpp"
#include "teleop/dds/ownership.hpp"

namespace teleop::dds {

/// What the middleware says about a received sample.
struct SampleMeta {
  std::int64_t source_stamp_ns;     // writer's source timestamp, CLOCK_REALTIME
  std::int64_t reception_stamp_ns;  // reception time, CLOCK_REALTIME
  WriterId writer{};                // GUID of the writer that published it
};

/// Counts of a delay line and the error of the delay it added (release time minus due time).
/// The errors go into a fixed-bin histogram (bounded memory over any run): count, mean and
/// max are exact, p99 within error_relative_bound of the true nearest-rank p99.
struct DelayStats {
  std::uint64_t released = 0;
  std::uint64_t dropped = 0;   // by drop_ratio
  std::uint64_t overflow = 0;  // more than kMaxInFlight in flight: dropped, counted
  bool realtime = false;       // the release thread runs at SCHED_FIFO priority
  double error_mean_ms = 0, error_p99_ms = 0, error_max_ms = 0;
  double error_relative_bound = 0;  // of error_p99_ms (0.01: 1 %); below 1 us absolute
};

/// One line: "released N, dropped D, overflow O; delay error mean/p99/max X/Y/Z ms".
std::string describe(const DelayStats& stats);

template <typename Sample>
class DelayLine {
 public:
  using Deliver = std::function<void(const Sample&, const SampleMeta&)>;
  static constexpr std::size_t kMaxInFlight = 200'000;
  /// The most that a slewing CLOCK_REALTIME can lag behind a wait on CLOCK_MONOTONIC and still
  /// be waited for (500 ppm of a 4 s delay); see run().
  static constexpr std::int64_t kMaxSlewWaitNs = 2'000'000;

  DelayLine(const DelayPolicy& policy, Deliver deliver)
      : schedule_(policy), deliver_(std::move(deliver)), thread_([this] { run(); }) {}
  ~DelayLine() {
    {
      const std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  DelayLine(const DelayLine&) = delete;
  DelayLine& operator=(const DelayLine&) = delete;

  /// Called on the middleware's thread for every received sample.
  void push(const Sample& sample, const SampleMeta& meta) {
    const std::lock_guard lock(mutex_);
    const auto due = schedule_.admit(meta.source_stamp_ns, meta.reception_stamp_ns);
    if (!due) return;
    if (queue_.size() >= kMaxInFlight) {
      ++overflow_;
      return;
    }
    // Due on CLOCK_REALTIME, waited for on CLOCK_MONOTONIC (immune to clock steps later).
    const std::int64_t due_mono = monotonic_ns() + (*due - realtime_ns());
    queue_.push_back(Item{sample, meta, *due, due_mono});
    if (queue_.size() == 1) wake_.notify_one();
  }

  DelayStats stats() const {
    const std::lock_guard lock(mutex_);
    DelayStats s;
    s.realtime = realtime_;
    s.released = released_;
    s.dropped = schedule_.dropped();
    s.overflow = overflow_;
    s.error_mean_ms = errors_ms_.mean();
    s.error_p99_ms = errors_ms_.percentile(99);
    s.error_max_ms = errors_ms_.max();
    s.error_relative_bound = errors_ms_.relative_error();
    return s;
  }

 private:
  struct Item {
    Sample sample;
    SampleMeta meta;
    std::int64_t due_ns;       // CLOCK_REALTIME
    std::int64_t due_mono_ns;  // CLOCK_MONOTONIC
  };

  void run() {
    prctl(PR_SET_TIMERSLACK, 1UL);  // wake within microseconds of the due time, not 50 us late
    // A real-time priority, where the process may have one (root, CAP_SYS_NICE), keeps the
    // release on time when the machine is busy; otherwise the thread stays SCHED_OTHER.
    sched_param param{};
    param.sched_priority = 10;
    realtime_ = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) == 0;
    std::unique_lock lock(mutex_);
    while (true) {
      wake_.wait(lock, [this] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      const std::int64_t due_mono = queue_.front().due_mono_ns;
      if (monotonic_ns() < due_mono) {
        // Woken early only by stop: new samples are never due before the head.
        const auto deadline = std::chrono::steady_clock::time_point(std::chrono::nanoseconds(due_mono));
        wake_.wait_until(lock, deadline, [this] { return stop_; });
        if (stop_) return;
        if (monotonic_ns() < due_mono) continue;
      }
      // CLOCK_REALTIME may run slower than CLOCK_MONOTONIC while NTP slews it (by at most
      // 500 ppm: 0.1 ms over a 200 ms delay). Wait out such a remainder, so that a sample is
      // never released before its due time on the clock that stamped it; a larger gap is a
      // step of the clock, which is not waited for.
      const std::int64_t remainder = queue_.front().due_ns - realtime_ns();
      if (remainder > 0 && remainder <= kMaxSlewWaitNs) {
        queue_.front().due_mono_ns = monotonic_ns() + remainder;
        continue;
      }
      Item item = std::move(queue_.front());
      queue_.pop_front();
      lock.unlock();
      const std::int64_t released_at = realtime_ns();
      deliver_(item.sample, item.meta);
      lock.lock();
      ++released_;
      errors_ms_.add(static_cast<double>(released_at - item.due_ns) * 1e-6);
    }
  }

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  DelaySchedule schedule_;        // under mutex_
  std::deque<Item> queue_;        // under mutex_
  Histogram errors_ms_{{.lowest = 1e-3, .highest = 1e6, .relative_error = 0.01}};  // mutex_
  std::uint64_t released_ = 0;    // under mutex_
  std::uint64_t overflow_ = 0;    // under mutex_
  bool stop_ = false;             // under mutex_
  std::atomic<bool> realtime_{false};
  Deliver deliver_;
  std::thread thread_;            // last: starts after everything above exists
};

}  // namespace teleop::dds
