// teleop-map: the offline mapping. Runs the same teleop::mapping functions as teleop-mapper
// over a CSV file, with no DDS (formats in ../shared/spec/interfaces.md and docs/).
//
//   input:  stamp_ns,v0,...,vN-1            one glove sample a line, or a recorded
//           session's glove.csv (or the session folder), docs/session.md
//   output: stamp_ns,mode,gt,alpha0,...,alpha8,progress,j0,...,jM-1
//
// A malformed line fails the run with its line number; the output is written to a temporary
// file and renamed at the end, so a failed run leaves no output behind.

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <filesystem>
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
#include "teleop/gesture/direct.hpp"
#include "teleop/gesture/gesture.hpp"
#include "teleop/mapping/hybrid.hpp"
#include "teleop/session/session.hpp"

namespace teleop::map {
namespace {

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

template <typename T>
bool parse_number(std::string_view field, T& out) {
  while (!field.empty() && field.front() == ' ') field.remove_prefix(1);
  while (!field.empty() && (field.back() == ' ' || field.back() == '\r')) field.remove_suffix(1);
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), out);
  return ec == std::errc() && end == field.data() + field.size();
}

struct Counts {
  std::size_t samples = 0;
  std::size_t pose_samples = 0;
};

/// Appends `,v` in the shortest form that reads back as the same double.
void put_number(std::string& out, double v) {
  out += ',';
  append_double(out, v);
}

/// Paper 2's mappings, when --mapping is gesture or direct (models loaded before the run).
struct LearnedMappings {
  std::optional<gesture::GestureMapping> gesture;
  std::optional<gesture::DirectMapping> direct;
  bool active() const { return gesture || direct; }
};

/// One glove sample of the input: its stamp and values, and where it came from.
struct InputSample {
  std::int64_t stamp_ns = 0;
  std::vector<double> values;
  std::size_t line = 0;
};

/// The plain input format, read line by line: stamp_ns,v0,...,vN-1.
class PlainInput {
 public:
  PlainInput(const std::string& path, std::size_t channels) : path_(path), in_(path) {
    if (!in_) throw Error(path + ": cannot open the input file");
    std::string line;
    if (!std::getline(in_, line)) throw InputError(path, 1, "empty file, expected a header line");
    const auto header = split(line);
    if (header.size() != channels + 1 || header[0] != "stamp_ns") {
      throw InputError(path, 1,
                       "expected the header stamp_ns,v0,...,v" + std::to_string(channels - 1) +
                           " (" + std::to_string(channels + 1) +
                           " columns) or a recorded session's glove.csv, got " +
                           std::to_string(header.size()) + " columns");
    }
    sample_.values.resize(channels);
  }
  const InputSample* next() {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_no_;
      if (line.empty() || line == "\r") continue;
      const auto fields = split(line);
      const std::size_t channels = sample_.values.size();
      if (fields.size() != channels + 1) {
        throw InputError(path_, line_no_,
                         "expected " + std::to_string(channels + 1) + " fields, got " +
                             std::to_string(fields.size()));
      }
      long long stamp = 0;
      if (!parse_number(fields[0], stamp)) {
        throw InputError(path_, line_no_,
                         "stamp_ns is not an integer: '" + std::string(fields[0]) + "'");
      }
      for (std::size_t c = 0; c < channels; ++c) {
        if (!parse_number(fields[c + 1], sample_.values[c])) {
          throw InputError(path_, line_no_,
                           "v" + std::to_string(c) + " is not a number: '" +
                               std::string(fields[c + 1]) + "'");
        }
      }
      sample_.stamp_ns = static_cast<std::int64_t>(stamp);
      sample_.line = line_no_;
      return &sample_;
    }
    return nullptr;
  }

 private:
  std::string path_;
  std::ifstream in_;
  std::size_t line_no_ = 1;
  InputSample sample_;
};

Counts run_mapping(const config::MappingConfig& config, mapping::MappingKind kind,
                   const LearnedMappings& learned, const std::string& in_path,
                   const std::string& out_path) {
  const std::size_t channels =
      learned.active() ? gesture::kGloveAngles : config.joint_space.layout.channel_count;
  const std::size_t joints = learned.active() ? gesture::kMotors : mapping::kSahJointCount;
  // A session's glove file is read whole (with file and line on any error); a plain CSV is
  // streamed.
  std::vector<InputSample> recorded;
  std::optional<PlainInput> plain;
  std::string source = in_path;
  if (session::is_session(in_path)) {
    source = session::topic_path(in_path, session::TopicId::kGlove);
    for (auto& g : session::read_glove(in_path)) {
      if (g.values.size() != channels) {
        throw InputError(source, g.header.line,
                         "expected " + std::to_string(channels) + " glove values, got " +
                             std::to_string(g.values.size()));
      }
      recorded.push_back({g.header.stamp_ns, std::move(g.values), g.header.line});
    }
  } else {
    plain.emplace(in_path, channels);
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

  // The same object teleop-mapper runs; time is each sample's stamp_ns.
  mapping::HybridMapping mapper(kind, config.joint_space, config.fuzzy, config.poses,
                                config.hybrid);
  Counts counts;
  while (const InputSample* in = next()) {
    if (learned.active()) {
      const auto lr =
          learned.gesture ? learned.gesture->map(in->values) : learned.direct->map(in->values);
      if (!lr) throw InputError(source, in->line, "a glove angle is not finite");
      out += std::to_string(in->stamp_ns) + ',' + (learned.gesture ? "gesture" : "direct") + ',' +
             std::to_string(lr->gesture);
      for (int a = 0; a < 9; ++a) put_number(out, 0.0);
      put_number(out, lr->progress);
      for (double j : lr->motors) put_number(out, j);
      out += '\n';
      ++counts.samples;
      continue;
    }
    const auto r = mapper.step(in->values, in->stamp_ns);
    if (!r) throw InputError(source, in->line, "a channel the mapping reads is not finite");
    out += std::to_string(in->stamp_ns) + ',' + std::string(mapping::output_mode_name(r->mode)) +
           ',' + std::to_string(mapping::gt_of(r->gt));
    for (double a : r->alpha) put_number(out, a);
    put_number(out, r->progress);
    for (double j : r->joints) put_number(out, j);
    out += '\n';
    if (r->mode == mapping::OutputMode::kPose) ++counts.pose_samples;
    ++counts.samples;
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
    map::LearnedMappings learned;
    const auto& l = config.learned;
    try {
      if (mapping_name == "gesture") {
        learned.gesture.emplace(gesture::load_gesture_model(l.gesture_model), l.waypoints);
      } else if (mapping_name == "direct") {
        learned.direct.emplace(gesture::load_direct_model(l.direct_model), l.groups,
                               l.direct_model);
      }
    } catch (const learning::ModelError& e) {
      throw ConfigError(common.config.empty() ? "(built-in defaults)" : common.config, e.what());
    }
    try {
      const auto kind =
          mapping::mapping_kind_from_name(mapping_name).value_or(mapping::MappingKind::kHybrid);
      const auto counts = map::run_mapping(config, kind, learned, in_path, out_path);
      log::info("mapped ", counts.samples, " samples (", mapping_name, ", ", counts.pose_samples,
                " in pose mode) -> ", out_path);
    } catch (const Error& e) {
      log::error(e.what());
      return app::kExitFailure;
    }
    return app::kExitOk;
  });
}
