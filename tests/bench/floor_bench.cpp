// teleop-bench-floor: the floor the pipeline is measured against, in the same run.
//   --role pub    publishes HandCommand-sized samples on teleop/hand/command at --rate Hz,
//                 stamped with CLOCK_REALTIME, once --wait-readers readers have matched
//   --role sub    receives them and writes one CSV line per sample: seq,stamp_ns,recv_ns
//                 (the one-way latency of one DDS hop, same host, same clock)
//   --role timer  the machine's wake-up precision: a thread released at due times --rate Hz
//                 apart the way the delay line releases samples (condition variable,
//                 1 ns timer slack, SCHED_FIFO where permitted); CSV lines due_ns,woke_ns
// The publisher and the subscriber are the project's own Participant, Writer and Reader
// (common/dds) with the QoS file and topic profile the pipeline uses (--qos), so one hop
// here is what one hop costs in the pipeline with no component work around it.

#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "teleop/app/app.hpp"
#include "teleop/core/error.hpp"
#include "teleop/core/file.hpp"
#include "teleop/core/log.hpp"
#include "teleop/core/shutdown.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"

namespace teleop::bench {
namespace {

struct Options {
  std::string role;
  double rate_hz = 100.0;
  double duration_s = 5.0;
  int wait_readers = 1;
  std::string out;
};

/// Writes `rows` to `path` atomically (write_file_atomic): never half a file.
void write_csv(const std::string& path, const std::string& header,
               const std::vector<std::pair<std::int64_t, std::int64_t>>& rows,
               const std::vector<std::uint64_t>* seqs) {
  std::string f = header + '\n';
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (seqs != nullptr) f += std::to_string((*seqs)[i]) + ',';
    f += std::to_string(rows[i].first) + ',' + std::to_string(rows[i].second) + '\n';
  }
  write_file_atomic(path, f);
}

HandCommand floor_sample(const std::string& source) {
  // The size of a mapper's command: 13 joints, 9 memberships, a source name like its own.
  HandCommand c;
  c.header().source(source);
  c.mode(MODE_JOINT);
  c.joints(std::vector<double>(13, 0.1));
  return c;
}

int run_pub(const Options& o, const dds::ParticipantOptions& p) {
  dds::Participant participant(p);
  dds::Writer<HandCommandPubSubType> writer(participant, dds::kHandCommand);
  (void)dds::wait_for_readers(writer, o.wait_readers, 10 * kNsPerS);
  HandCommand sample = floor_sample(p.name);
  HandCommandPubSubType type;
  log::info("sample: ", type.getSerializedSizeProvider(&sample)(), " bytes serialized");
  RateTimer timer(o.rate_hz);
  const std::int64_t end = monotonic_ns() + static_cast<std::int64_t>(o.duration_s * 1e9);
  std::uint64_t seq = 0, failed = 0;
  while (!shutdown_requested() && monotonic_ns() < end) {
    timer.wait();
    const std::int64_t now = realtime_ns();
    sample.header().seq(seq++);
    sample.header().stamp_ns(now);
    sample.header().origin_stamp_ns(now);
    if (!writer.write(sample)) ++failed;
  }
  log::info("published ", seq, " samples at ", o.rate_hz, " Hz (", failed, " refused)");
  // As the components do at exit: a reliable reader may still be repairing the last samples.
  if (!writer.wait_for_acknowledgments(2 * kNsPerS)) {
    log::warn("not every sample was acknowledged within 2 s");
  }
  return failed == 0 ? app::kExitOk : app::kExitFailure;
}

int run_sub(const Options& o, const dds::ParticipantOptions& p) {
  std::mutex mutex;
  std::vector<std::pair<std::int64_t, std::int64_t>> rows;
  std::vector<std::uint64_t> seqs;
  rows.reserve(static_cast<std::size_t>(o.rate_hz * o.duration_s * 1.2) + 16);
  seqs.reserve(rows.capacity());
  {
    dds::Participant participant(p);
    dds::Reader<HandCommandPubSubType> reader(
        participant, dds::kHandCommand, [&](const HandCommand& c, const dds::SampleMeta&) {
          const std::int64_t now = realtime_ns();
          const std::lock_guard lock(mutex);
          rows.emplace_back(c.header().stamp_ns(), now);
          seqs.push_back(c.header().seq());
        });
    const std::int64_t end = monotonic_ns() + static_cast<std::int64_t>(o.duration_s * 1e9);
    while (!shutdown_requested() && monotonic_ns() < end) (void)wait_for_shutdown(50 * kNsPerMs);
  }
  write_csv(o.out, "seq,stamp_ns,recv_ns", rows, &seqs);
  log::info("received ", rows.size(), " samples; ", o.out);
  return app::kExitOk;
}

int run_timer(const Options& o) {
  prctl(PR_SET_TIMERSLACK, 1UL);
  sched_param param{};
  param.sched_priority = 10;
  const bool fifo = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) == 0;
  std::mutex mutex;
  std::condition_variable never;
  std::vector<std::pair<std::int64_t, std::int64_t>> rows;
  const auto period = static_cast<std::int64_t>(1e9 / o.rate_hz);
  const std::int64_t start = monotonic_ns();
  const std::int64_t end = start + static_cast<std::int64_t>(o.duration_s * 1e9);
  std::unique_lock lock(mutex);
  for (std::int64_t due = start + period; due < end && !shutdown_requested(); due += period) {
    const auto deadline = std::chrono::steady_clock::time_point(std::chrono::nanoseconds(due));
    never.wait_until(lock, deadline, [] { return shutdown_requested(); });
    rows.emplace_back(due, monotonic_ns());
  }
  write_csv(o.out, "due_ns,woke_ns", rows, nullptr);
  log::info(rows.size(), " wake-ups at ", o.rate_hz, " Hz", fifo ? " (SCHED_FIFO)" : "",
            "; ", o.out);
  return app::kExitOk;
}

}  // namespace
}  // namespace teleop::bench

int main(int argc, char** argv) {
  using namespace teleop;
  using namespace teleop::bench;
  CLI::App cli{"teleop-bench-floor: one DDS hop (pub/sub) or the wake-up precision (timer)"};
  app::CommonOptions common;
  app::add_common_options(cli, common);
  Options o;
  cli.add_option("--role", o.role, "pub, sub or timer")
      ->required()
      ->check(CLI::IsMember({"pub", "sub", "timer"}));
  cli.add_option("--rate", o.rate_hz, "samples (or wake-ups) per second")
      ->check(CLI::Range(1.0, 10000.0));
  cli.add_option("--duration", o.duration_s, "seconds to publish, listen or wake")
      ->check(CLI::Range(0.1, 3600.0));
  cli.add_option("--wait-readers", o.wait_readers, "pub: readers to wait for (at most 10 s)")
      ->check(CLI::Range(0, 16));
  cli.add_option("--out", o.out, "sub, timer: the CSV to write");
  return app::run(cli, argc, argv, "bench-floor", common, [&] {
    if (o.role != "pub" && o.out.empty()) throw ConfigError("command line", "--out", "", "a CSV path (--role " + o.role + ")");
    const teleop::dds::ParticipantOptions p{common.domain, common.qos,
                                            app::instance_name(common, "bench-floor")};
    if (o.role == "pub") return run_pub(o, p);
    if (o.role == "sub") return run_sub(o, p);
    return run_timer(o);
  });
}
