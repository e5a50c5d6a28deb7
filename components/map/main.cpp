// teleop-map: the offline mapping. Runs the same hand pipeline as teleop-mapper
// (teleop::pipeline) over a CSV file, with no DDS (formats in docs/mapping.md and
// docs/session.md).
//
//   input:  stamp_ns,v0,...,vN-1            one glove sample a line, or a recorded
//           session's glove.csv (or the session folder), docs/session.md
//   output: stamp_ns,mode,gt,alpha0,...,alpha8,progress,j0,...,jM-1
//
// Both inputs are read by the project's one CSV reader (teleop::csv): a malformed line fails
// the run with its file and line; a file cut mid-line is read up to its last whole line and
// the cut is reported. The output is written to a temporary file and renamed at the end, so
// a failed run leaves no output behind.

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "teleop/app/app.hpp"
#include "teleop/config/mapping_config.hpp"
#include "teleop/core/error.hpp"
#include "teleop/core/file.hpp"
#include "teleop/core/format.hpp"
#include "teleop/core/log.hpp"
#include "teleop/csv/csv.hpp"
#include "teleop/pipeline/hand_pipeline.hpp"
#include "teleop/session/session.hpp"

namespace teleop::map {
namespace {

struct Counts {
  std::size_t samples = 0;
  std::size_t pose_samples = 0;
};

/// Appends `,v` in the shortest form that reads back as the same double.
void put_number(std::string& out, double v) {
  out += ',';
  append_double(out, v);
}

/// One glove sample of the input: its stamp and values, and where it came from.
struct InputSample {
  std::int64_t stamp_ns = 0;
  pipeline::GloveKind glove = pipeline::GloveKind::kCyberGloveRaw22;
  std::vector<double> values;
  std::size_t line = 0;
};

/// The plain input format, read row by row: stamp_ns,v0,...,vN-1 (its glove is the one the
/// mapping reads).
class PlainInput {
 public:
  PlainInput(const std::string& path, std::size_t channels, pipeline::GloveKind glove) : in_(path) {
    std::vector<std::string> header{"stamp_ns"};
    for (std::size_t c = 0; c < channels; ++c) header.push_back("v" + std::to_string(c));
    if (in_.columns().size() != header.size()) {
      throw InputError(path, 1,
                       "expected the header stamp_ns,v0,...,v" + std::to_string(channels - 1) +
                           " (" + std::to_string(header.size()) +
                           " columns) or a recorded session's glove.csv, got " +
                           std::to_string(in_.columns().size()) + " columns");
    }
    in_.expect_columns(header, true);  // the same count: names the first wrong column
    sample_.glove = glove;
    sample_.values.resize(channels);
  }
  const InputSample* next() {
    const csv::Row* row = in_.next();
    if (row == nullptr) {
      if (in_.cut_line() != 0) log::warn(in_.cut_message());
      return nullptr;
    }
    sample_.stamp_ns = row->number<std::int64_t>(0);
    for (std::size_t c = 0; c < sample_.values.size(); ++c) {
      sample_.values[c] = row->number<double>(c + 1);
    }
    sample_.line = row->line();
    return &sample_;
  }

 private:
  csv::Reader in_;
  InputSample sample_;
};

Counts run_mapping(pipeline::HandPipeline& hand, const std::string& in_path,
                   const std::string& out_path) {
  const std::size_t channels = hand.channels();
  const std::size_t joints = hand.joints();
  // A session's glove file is read whole (with file and line on any error, every check of
  // docs/session.md); a plain CSV is streamed.
  std::vector<InputSample> recorded;
  std::optional<PlainInput> plain;
  std::string source = in_path;
  if (session::is_session(in_path)) {
    source = session::topic_path(in_path, session::TopicId::kGlove);
    for (auto& g : session::read_glove(in_path)) {
      // The session reader checked the model: one of the glove kinds, number for number.
      const auto glove = static_cast<pipeline::GloveKind>(g.model);
      if (!hand.reads(glove)) {
        throw InputError(source, g.header.line,
                         "column 'model': got '" + std::string(pipeline::glove_kind_name(glove)) +
                             "', expected " + std::string(pipeline::glove_kind_name(hand.glove())) +
                             (hand.glove() == pipeline::GloveKind::kCyberGloveRaw22
                                  ? " or cyberglove_raw18"
                                  : "") +
                             " (the glove the " + hand.mapping() + " mapping reads)");
      }
      if (g.values.size() != hand.channels(glove)) {
        throw InputError(source, g.header.line,
                         "expected " + std::to_string(hand.channels(glove)) +
                             " glove values, got " + std::to_string(g.values.size()));
      }
      recorded.push_back({g.header.stamp_ns, glove, std::move(g.values), g.header.line});
    }
  } else {
    plain.emplace(in_path, channels, hand.glove());
  }
  std::size_t next_recorded = 0;
  const auto next = [&]() -> const InputSample* {
    if (plain) return plain->next();
    return next_recorded < recorded.size() ? &recorded[next_recorded++] : nullptr;
  };

  // Written whole at the end (write_file_atomic): an error on any line leaves no output.
  std::string out = "stamp_ns,mode,gt";
  for (int i = 0; i < 9; ++i) out += ",alpha" + std::to_string(i);
  out += ",progress";
  for (std::size_t j = 0; j < joints; ++j) out += ",j" + std::to_string(j);
  out += '\n';

  // The pipeline teleop-mapper runs; time is each sample's stamp_ns.
  pipeline::HandOutput r;
  Counts counts;
  while (const InputSample* in = next()) {
    if (hand.step(in->glove, in->values, in->stamp_ns, r) != pipeline::StepStatus::kOk) {
      throw InputError(source, in->line,
                       hand.glove() == pipeline::GloveKind::kJointAngles20
                           ? "a glove angle is not finite"
                           : "a channel the mapping reads is not finite");
    }
    out += std::to_string(in->stamp_ns) + ',' + std::string(pipeline::command_mode_name(r.mode)) +
           ',' + std::to_string(r.grasp_type);
    for (double a : r.alpha) put_number(out, a);
    put_number(out, r.progress);
    for (double j : r.joints) put_number(out, j);
    out += '\n';
    if (r.mode == pipeline::CommandMode::kPose) ++counts.pose_samples;
    ++counts.samples;
  }
  // An input with no sample is refused like any bad input (exit 1, no output): a file of
  // commands mapped from nothing would look like a run that worked (README, "Empty inputs").
  if (counts.samples == 0) {
    throw Error(source + ": no glove sample to map (the file holds none: cut short, or the "
                         "recording ended before the first sample)");
  }
  write_file_atomic(out_path, out);
  return counts;
}

}  // namespace
}  // namespace teleop::map

int main(int argc, char** argv) {
  using namespace teleop;
  CLI::App cli{"teleop-map: the offline mapping of a glove CSV into hand commands (no DDS)"};
  app::CommonOptions common;
  app::add_common_options(cli, common);
  std::string mapping_name = "hybrid";
  std::string in_path;
  std::string out_path;
  cli.add_option("--mapping", mapping_name,
                 "mapping: joint (paper 1, Algorithms 1-4), fuzzy (grasp recognition + pose "
                 "mapping only), hybrid (Section V, switched as the config's hybrid section says); "
                 "paper 2 on 20 glove joint angles (input stamp_ns,v0..v19, output j0..j11): "
                 "gesture (SVM gesture, progress, waypoint playback), direct (finger-group MLPs)")
      ->check(CLI::IsMember({"joint", "fuzzy", "hybrid", "gesture", "direct"}))
      ->capture_default_str();
  std::string calibration;
  cli.add_option("--calibration", calibration,
                 "glove calibration: a file written by teleop-calibrate, or a user name "
                 "(config/calibration/USER.yaml); replaces the config's calibration section");
  cli.add_option("--in", in_path,
                 "input CSV: stamp_ns,v0,...,vN-1, or a recorded session's glove.csv (or its "
                 "folder)")->required();
  cli.add_option("--out", out_path, "output CSV of commands")->required();
  return app::run(cli, argc, argv, "map", common, app::kExitFailure, [&]() -> int {
    config::MappingConfig config = config::load_mapping_config(common.config);
    log::info("calibration: ",
              config::apply_calibration_option(calibration, common.config, config));
    pipeline::HandPipeline hand(mapping_name, config, common.config);
    try {
      const auto counts = map::run_mapping(hand, in_path, out_path);
      log::info("mapped ", counts.samples, " samples (", mapping_name, ", ", counts.pose_samples,
                " in pose mode) -> ", out_path);
    } catch (const Error& e) {
      log::error(e.what());
      return app::kExitFailure;
    }
    return app::kExitOk;
  });
}
