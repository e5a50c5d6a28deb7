// teleop-calibrate: per-user glove calibration (docs/calibration.md). Live, it prompts the
// user through teleop::calibration::kProtocol while it records teleop/glove; from a recorded
// session (--from SESSION) it uses the session's glove samples. It computes each channel's
// range from percentiles, reports the channels that barely moved, and writes
// config/calibration/<user>.yaml (or --out), never half-written.

#include <unistd.h>

#include <cstdio>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "teleop/app/app.hpp"
#include "teleop/calibration/calibration.hpp"
#include "teleop/config/mapping_config.hpp"
#include "teleop/core/error.hpp"
#include "teleop/core/format.hpp"
#include "teleop/core/log.hpp"
#include "teleop/core/shutdown.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/gloves/glove_model.hpp"
#include "teleop/session/session.hpp"

namespace teleop::calibrate {
namespace {

/// Raw CyberGlove samples, all of one model: the 22 channels, or the 18 of a glove without
/// the DIP sensors (cyberglove_raw18, its values in channel order).
struct RawSamples {
  GloveModel model = GLOVE_CYBERGLOVE_RAW22;
  std::vector<std::vector<double>> values;
  /// The channel of each value, for calibration::compute (empty: all 22 in order).
  std::vector<std::size_t> channels() const {
    if (model != GLOVE_CYBERGLOVE_RAW18) return {};
    return {gloves::kRaw18Channels.begin(), gloves::kRaw18Channels.end()};
  }
};

bool is_raw(GloveModel m) { return m == GLOVE_CYBERGLOVE_RAW22 || m == GLOVE_CYBERGLOVE_RAW18; }

/// Records teleop/glove while the user follows the protocol, showing each step's progress.
class LiveCalibration {
 public:
  LiveCalibration(std::size_t channels, double wait_s, const dds::ParticipantOptions& options)
      : channels_(channels),
        wait_s_(wait_s),
        participant_(options),
        reader_(participant_, dds::kGlove,
                [this](const GloveSample& s, const dds::SampleMeta&) { on_sample(s); }) {}
  LiveCalibration(const LiveCalibration&) = delete;
  LiveCalibration& operator=(const LiveCalibration&) = delete;

  /// Runs the protocol; returns the samples recorded (empty when interrupted).
  RawSamples run() {
    std::fprintf(stderr, "calibration: %zu steps, %.0f s. Put the glove on; the protocol "
                         "starts with the first glove sample.\n",
                 calibration::kProtocol.size(), calibration::protocol_duration_s());
    const std::int64_t wait_end = monotonic_ns() + duration_ns(wait_s_);  // clamped: --wait 1e300
    while (started_ns() == 0) {
      if (wait_for_shutdown(50 * kNsPerMs)) return {};
      if (monotonic_ns() > wait_end) {
        throw Error("no sample on " + std::string(dds::kGlove.name) + " within " +
                    format_double(wait_s_) + " s (is teleop-glove running on this domain?)");
      }
    }
    const double total = calibration::protocol_duration_s();
    const bool tty = ::isatty(STDERR_FILENO) == 1;
    std::size_t shown = calibration::kProtocol.size();
    while (true) {
      const double t = static_cast<double>(monotonic_ns() - started_ns()) * 1e-9;
      if (t >= total) break;
      const std::size_t step = calibration::step_at(t);
      if (step != shown) {
        shown = step;
        if (tty) std::fprintf(stderr, "\n");
        std::fprintf(stderr, "step %zu/%zu %s: %s (%.0f s)\n", step + 1,
                     calibration::kProtocol.size(), calibration::kProtocol[step].name,
                     calibration::kProtocol[step].instruction,
                     calibration::kProtocol[step].duration_s);
      }
      if (tty) {
        const int done = static_cast<int>(40.0 * t / total);
        std::fprintf(stderr, "\r  [%.*s%*s] %4.1f / %.0f s, %zu samples", done,
                     "########################################", 40 - done, "", t, total,
                     count());
      }
      if (wait_for_shutdown(100 * kNsPerMs)) return {};
    }
    if (tty) std::fprintf(stderr, "\n");
    const std::lock_guard lock(mutex_);
    log::info("recorded ", samples_.values.size(), " glove samples of ",
              session::glove_model_name(samples_.model), " (", rejected_,
              " rejected: not raw CyberGlove values of the first sample's model)");
    return samples_;
  }

 private:
  void on_sample(const GloveSample& s) {
    const std::lock_guard lock(mutex_);
    // The first raw sample's model is the glove's; a sample of another is not of it.
    const std::size_t width = s.model() == GLOVE_CYBERGLOVE_RAW18
                                  ? gloves::kRaw18Channels.size()
                                  : channels_;
    if (!is_raw(s.model()) || s.values().size() != width ||
        (started_ != 0 && s.model() != samples_.model)) {
      ++rejected_;
      return;
    }
    if (started_ == 0) {
      started_ = monotonic_ns();
      samples_.model = s.model();
    }
    if (static_cast<double>(monotonic_ns() - started_) * 1e-9 <
        calibration::protocol_duration_s()) {
      samples_.values.push_back(s.values());
    }
  }
  std::int64_t started_ns() {
    const std::lock_guard lock(mutex_);
    return started_;
  }
  std::size_t count() {
    const std::lock_guard lock(mutex_);
    return samples_.values.size();
  }

  std::size_t channels_;
  double wait_s_;
  std::mutex mutex_;
  std::int64_t started_ = 0;
  RawSamples samples_;
  std::size_t rejected_ = 0;
  // DDS entities last: the reader calls back into the members above.
  dds::Participant participant_;
  dds::Reader<GloveSamplePubSubType> reader_;
};

/// The raw CyberGlove samples of a session (one glove file holds one model).
RawSamples from_session(const std::string& path) {
  RawSamples out;
  for (auto& g : session::read_glove(path)) {
    if (!is_raw(g.model)) continue;
    out.model = g.model;
    out.values.push_back(std::move(g.values));
  }
  log::info("read ", out.values.size(), " CyberGlove samples (", session::glove_model_name(out.model),
            ") from ", session::topic_path(path, session::TopicId::kGlove));
  return out;
}

void print_result(const calibration::Result& r, const std::vector<mapping::Range>& previous) {
  std::printf("channel   x_min   x_max    span  %s\n", "");
  for (std::size_t c = 0; c < r.channels.size(); ++c) {
    const auto& ch = r.channels[c];
    if (ch.absent) {
      std::printf("%7zu       -       -       -  ABSENT: the glove has no such sensor; kept "
                  "the previous range\n", c);
      continue;
    }
    std::printf("%7zu %7.1f %7.1f %7.1f  %s\n", c, ch.seen.min, ch.seen.max,
                ch.seen.max - ch.seen.min,
                ch.moved ? "" : "BARELY MOVED: kept the previous range");
  }
  const auto unmoved = r.unmoved();
  const auto absent = r.absent();
  std::printf("%zu samples; %zu of %zu channels calibrated", r.samples,
              r.channels.size() - unmoved.size() - absent.size(), r.channels.size());
  if (!absent.empty()) {
    std::printf("; absent (no such sensor):");
    for (std::size_t c : absent) std::printf(" %zu", c);
  }
  if (!unmoved.empty()) {
    std::printf("; barely moved:");
    for (std::size_t c : unmoved) {
      std::printf(" %zu (kept %.0f..%.0f)", c, previous[c].min, previous[c].max);
    }
  }
  std::printf("\n");
  std::fflush(stdout);
}

}  // namespace
}  // namespace teleop::calibrate

int main(int argc, char** argv) {
  using namespace teleop;
  using namespace teleop::calibrate;
  CLI::App cli{
      "teleop-calibrate: per-user glove calibration, live from teleop/glove (a prompted "
      "protocol) or from a recorded session; writes config/calibration/<user>.yaml"};
  app::CommonOptions common;
  app::add_common_options(cli, common);
  std::string user;
  std::string from;
  std::string out;
  double wait_s = 30.0;
  calibration::Options options;
  cli.add_option("--user", user, "whose calibration this is (names the output file)")
      ->required();
  cli.add_option("--from", from, "a recorded session (folder or its glove.csv) instead of live");
  cli.add_option("--out", out, "output file (default config/calibration/<user>.yaml)");
  cli.add_option("--wait", wait_s, "live: longest wait for the first glove sample, s")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cli.add_option("--low-percentile", options.low_percentile, "x_min percentile, %")
      ->check(CLI::Range(0.0, 50.0))
      ->capture_default_str();
  cli.add_option("--high-percentile", options.high_percentile, "x_max percentile, %")
      ->check(CLI::Range(50.0, 100.0))
      ->capture_default_str();
  cli.add_option("--min-span", options.min_span,
                 "a channel spanning fewer raw counts barely moved and is not calibrated")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  return app::run(cli, argc, argv, "calibrate", common, app::kExitFailure, [&]() -> int {
    // The ranges a channel keeps when it barely moved: the mapping config's (--config).
    const config::MappingConfig base = config::load_mapping_config(common.config);
    const std::vector<mapping::Range>& previous = base.joint_space.channel_ranges;
    if (user.empty() || user.find('/') != std::string::npos) {
      throw ConfigError("command line", "--user", "'" + user + "'", "a name without '/'");
    }
    if (out.empty()) out = "config/calibration/" + user + ".yaml";
    RawSamples samples;
    std::string source;
    try {
      if (!from.empty()) {
        samples = from_session(from);
        source = "session " + from;
      } else {
        LiveCalibration live(previous.size(), wait_s,
                             {common.domain, common.qos, app::instance_name(common, "calibrate")});
        samples = live.run();
        if (shutdown_requested()) {
          log::warn("interrupted: nothing written");
          return app::kExitFailure;
        }
        source = "live teleop/glove, domain " + std::to_string(common.domain);
      }
      if (samples.model == GLOVE_CYBERGLOVE_RAW18 && previous.size() != 22) {
        throw ConfigError(common.config.empty() ? "(built-in defaults)" : common.config,
                          "glove.channels",
                          std::to_string(previous.size()),
                          "22 for an 18-sensor CyberGlove (its 18 values are channels of the 22)");
      }
      const calibration::Result result =
          calibration::compute(samples.values, previous, options, samples.channels());
      print_result(result, previous);
      calibration::write_file(out, result, options, {user, source});
      log::info("wrote ", out, " (use: --calibration ", user, ")");
    } catch (const ConfigError&) {
      throw;
    } catch (const Error& e) {
      log::error(e.what());
      return app::kExitFailure;
    }
    return app::kExitOk;
  });
}
