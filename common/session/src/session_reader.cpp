#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

#include "check.hpp"
#include "teleop/config/yaml.hpp"
#include "teleop/core/error.hpp"
#include "teleop/core/log.hpp"
#include "teleop/gloves/glove_model.hpp"
#include "teleop/session/mcap_session.hpp"
#include "teleop/session/session.hpp"

namespace teleop::session {
namespace {

namespace fs = std::filesystem;

constexpr std::array<const char*, 5> kHeaderColumns{"recv_ns", "seq", "stamp_ns",
                                                    "origin_stamp_ns", "source"};

std::vector<std::string> with_header(std::initializer_list<const char*> rest) {
  std::vector<std::string> c(kHeaderColumns.begin(), kHeaderColumns.end());
  c.insert(c.end(), rest.begin(), rest.end());
  return c;
}

RecordedHeader header_of(const csv::Row& row) {
  return {row.number<std::int64_t>(0),
          row.number<std::uint64_t>(1),
          row.number<std::int64_t>(2),
          row.number<std::int64_t>(3),
          row.text(4),
          row.line(),
          0};
}

// ---- The manifest ----

std::size_t line_of(const YAML::Node& n) {
  return n.Mark().is_null() ? 1 : static_cast<std::size_t>(n.Mark().line + 1);
}

[[noreturn]] void bad_key(const std::string& path, const YAML::Node& n, const std::string& key,
                          const std::string& expected) {
  const std::string value = n.IsScalar() ? "'" + n.Scalar() + "'" : "a non-scalar value";
  throw InputError(path, line_of(n), key + ": got " + value + ", expected " + expected);
}

YAML::Node required(const std::string& path, const YAML::Node& root, const std::string& key,
                    const std::string& expected) {
  const YAML::Node n = root[key];
  if (!n) throw InputError(path, 1, key + ": missing, expected " + expected);
  return n;
}

/// The manifest next to `path` (a session folder or one of its files), if there is one.
std::optional<Manifest> manifest_for(const std::string& path) {
  std::error_code ec;
  std::string dir = fs::is_directory(path, ec) ? path : fs::path(path).parent_path().string();
  if (dir.empty()) dir = ".";
  if (!fs::exists(dir + "/manifest.yaml", ec)) return std::nullopt;
  return read_manifest(dir);
}

// ---- Topic files ----

template <typename Sample>
Recording<Sample> finish(csv::Reader& in, std::vector<Sample> samples,
                         const std::optional<Manifest>& manifest) {
  Recording<Sample> rec;
  rec.path = in.path();
  rec.samples = std::move(samples);
  rec.summary.id = TopicId::kGlove;
  detail::Anomalies anomalies(in.path());
  std::vector<RecordedHeader*> headers;
  headers.reserve(rec.samples.size());
  for (Sample& s : rec.samples) headers.push_back(&s.header);
  detail::check_timeline(in.path(), manifest, headers, rec.summary, anomalies);
  rec.warnings = anomalies.finish();
  if (in.cut_line() != 0) rec.warnings.push_back(in.cut_message());
  return rec;
}

template <typename Sample>
std::vector<Sample> logged(Recording<Sample> rec) {
  for (const std::string& w : rec.warnings) log::warn(w);
  return std::move(rec.samples);
}

}  // namespace

const TopicInfo& info(TopicId id) { return kTopics[static_cast<std::size_t>(id)]; }

std::optional<TopicId> topic_from_name(const std::string& name) {
  for (const TopicInfo& t : kTopics) {
    std::string shortname = t.file;
    shortname.resize(shortname.size() - 4);  // ".csv"
    if (name == t.topic || name == shortname) return t.id;
  }
  return std::nullopt;
}

// The IDL's glove models are teleop::gloves' glove kinds, number for number.
static_assert(static_cast<int>(GLOVE_CYBERGLOVE_RAW22) ==
              static_cast<int>(gloves::GloveKind::kCyberGloveRaw22));
static_assert(static_cast<int>(GLOVE_JOINT_ANGLES20) ==
              static_cast<int>(gloves::GloveKind::kJointAngles20));
static_assert(static_cast<int>(GLOVE_CYBERGLOVE_RAW18) ==
              static_cast<int>(gloves::GloveKind::kCyberGloveRaw18));

const char* glove_model_name(GloveModel m) {
  return gloves::glove_model(static_cast<gloves::GloveKind>(m)).name;
}
const char* mapping_mode_name(MappingMode m) {
  switch (m) {
    case MODE_JOINT: return "joint";
    case MODE_POSE: return "pose";
    case MODE_GESTURE: return "gesture";
    case MODE_DIRECT: return "direct";
  }
  return "unknown";
}
const char* hand_status_name(HandStatus s) {
  switch (s) {
    case HAND_NO_COMMAND: return "NO_COMMAND";
    case HAND_OK: return "OK";
    case HAND_STALE_COMMAND: return "STALE_COMMAND";
    case HAND_SAFE_POSE: return "SAFE_POSE";
    case HAND_FAULT: return "FAULT";
    case HAND_BUS_OFF: return "BUS_OFF";
    case HAND_UNCONFIRMED: return "UNCONFIRMED";
  }
  return "UNKNOWN";
}
const char* arm_status_name(ArmStatus s) {
  switch (s) {
    case ARM_NO_COMMAND: return "NO_COMMAND";
    case ARM_TRACKING: return "TRACKING";
    case ARM_HOLDING: return "HOLDING";
    case ARM_STALE_COMMAND: return "STALE_COMMAND";
    case ARM_FAULT: return "FAULT";
  }
  return "UNKNOWN";
}

bool is_session(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec) || mcap_file(path)) return true;
  try {
    const csv::Reader in(path);  // the one reader: a byte order mark is skipped
    return !in.columns().empty() && in.columns().front() == "recv_ns";
  } catch (const Error&) {
    return false;  // the caller's own reader names what is wrong with it
  }
}

std::string topic_path(const std::string& path, TopicId id) {
  if (const auto file = mcap_file(path)) return *file;
  std::error_code ec;
  if (fs::is_directory(path, ec)) return path + "/" + info(id).file;
  return path;
}

Manifest read_manifest(const std::string& dir) {
  Manifest m;
  m.path = dir + "/manifest.yaml";
  // No anchors or aliases, bounded size and depth: checked before any tree is built.
  std::string text;
  try {
    text = config::read_yaml_text(m.path);
  } catch (const ConfigError& e) {
    throw Error(std::string(e.what()) + " (is " + dir + " a session folder?)");
  }
  YAML::Node root;
  try {
    root = config::parse_plain_yaml(text, m.path);
  } catch (const YAML::Exception& e) {
    throw InputError(m.path, static_cast<std::size_t>(e.mark.line + 1), e.msg);
  }
  if (!root.IsMap()) {
    throw InputError(m.path, 1, "expected a map of keys (format, version, status, ...)");
  }
  const YAML::Node format = required(m.path, root, "format", "teleop-session");
  if (!format.IsScalar() || format.Scalar() != "teleop-session") {
    bad_key(m.path, format, "format", "teleop-session");
  }
  const std::string version_text =
      std::to_string(kFormatVersion) + " (the version of the format this teleop-dds reads)";
  const YAML::Node version = required(m.path, root, "version", version_text);
  int v = 0;
  if (!version.IsScalar() || !csv::parse_field(version.Scalar(), v) || v != kFormatVersion) {
    bad_key(m.path, version, "version", version_text);
  }
  const YAML::Node status = required(m.path, root, "status", "recording or complete");
  if (!status.IsScalar() || (status.Scalar() != "recording" && status.Scalar() != "complete")) {
    bad_key(m.path, status, "status", "recording or complete");
  }
  m.status = status.Scalar();
  const YAML::Node start = required(m.path, root, "start_ns", "an integer (ns)");
  if (!start.IsScalar() || !csv::parse_field(start.Scalar(), m.start_ns)) {
    bad_key(m.path, start, "start_ns", "an integer (ns)");
  }
  if (m.status == "complete") {
    const std::string expected = "a duration in s, at least 0";
    const YAML::Node duration = required(m.path, root, "duration_s", expected);
    double d = 0.0;
    if (!duration.IsScalar() || !csv::parse_field(duration.Scalar(), d) || !std::isfinite(d) ||
        d < 0.0 || d > 1e9) {
      bad_key(m.path, duration, "duration_s", expected);
    }
    // d <= 1e9 s keeps d * 1e9 within an int64; the sum may still pass its end (a start_ns
    // near 2^63): such a span is no recorder's, and wrapping it would be undefined behaviour.
    std::int64_t end = 0;
    if (__builtin_add_overflow(m.start_ns, static_cast<std::int64_t>(std::llround(d * 1e9)),
                               &end)) {
      bad_key(m.path, duration, "duration_s",
              expected + ", that ends the session within the range of an int64 of ns (start_ns " +
                  std::to_string(m.start_ns) + " + duration_s * 1e9 is more than " +
                  std::to_string(std::numeric_limits<std::int64_t>::max()) + ")");
    }
    m.end_ns = end;
  }
  return m;
}

Recording<RecordedGlove> load_glove(const std::string& path) {
  if (const auto file = mcap_file(path)) return load_glove_mcap(*file);
  const std::optional<Manifest> manifest = manifest_for(path);
  csv::Reader in(topic_path(path, TopicId::kGlove));
  in.expect_columns(with_header({"model", "performed"}), false);
  const std::size_t first_value = kHeaderColumns.size() + 2;
  in.expect_numbered(first_value, "v");
  std::vector<RecordedGlove> out;
  while (const csv::Row* row = in.next()) {
    RecordedGlove g;
    g.header = header_of(*row);
    const std::string& model = row->text(5);
    if (const std::optional<gloves::GloveKind> kind = gloves::glove_kind_from_name(model)) {
      g.model = static_cast<GloveModel>(*kind);
    } else {
      row->bad(5, "cyberglove_raw22, joint_angles20 or cyberglove_raw18");
    }
    if (!out.empty() && g.model != out.front().model) {
      row->bad(5, std::string(glove_model_name(out.front().model)) + " as on line " +
                      std::to_string(out.front().header.line) +
                      " (one glove file holds one glove model)");
    }
    g.performed = row->number<int>(6);
    g.values.reserve(row->size() - first_value);
    for (std::size_t c = first_value; c < row->size(); ++c) {
      g.values.push_back(row->number<double>(c));
    }
    out.push_back(std::move(g));
  }
  Recording<RecordedGlove> rec = finish(in, std::move(out), manifest);
  rec.summary.id = TopicId::kGlove;
  detail::check_glove_values(rec);
  return rec;
}

Recording<RecordedWrist> load_wrist(const std::string& path) {
  if (const auto file = mcap_file(path)) return load_wrist_mcap(*file);
  const std::optional<Manifest> manifest = manifest_for(path);
  csv::Reader in(topic_path(path, TopicId::kWrist));
  in.expect_columns(with_header({"px", "py", "pz", "qw", "qx", "qy", "qz", "deadman"}), true);
  std::vector<RecordedWrist> out;
  while (const csv::Row* row = in.next()) {
    RecordedWrist w;
    w.header = header_of(*row);
    // The tracker's wrist CSV check (finite, a unit quaternion), values as recorded.
    const csv::PoseFields pose = row->pose(5);
    w.position = pose.position;
    w.orientation = pose.orientation;
    const int deadman = row->number<int>(12);
    if (deadman != 0 && deadman != 1) row->bad(12, "0 or 1");
    w.deadman = deadman == 1;
    out.push_back(w);
  }
  Recording<RecordedWrist> rec = finish(in, std::move(out), manifest);
  rec.summary.id = TopicId::kWrist;
  detail::check_wrist_values(rec);
  return rec;
}

std::vector<RecordedGlove> read_glove(const std::string& path) { return logged(load_glove(path)); }
std::vector<RecordedWrist> read_wrist(const std::string& path) { return logged(load_wrist(path)); }

SessionReport inspect(const std::string& dir) {
  const Manifest manifest = read_manifest(dir);
  SessionReport report;
  report.status = manifest.status;
  if (report.status != "complete") {
    report.warnings.push_back(manifest.path + ": status " + report.status +
                              ": the recorder did not finish (killed?); files hold every row up "
                              "to its last flush");
  }
  const std::set<std::string> text_columns{"source", "model", "mode", "status"};
  for (const TopicInfo& t : kTopics) {
    const std::string path = dir + "/" + t.file;
    std::error_code ec;
    if (!fs::exists(path, ec)) continue;
    if (fs::file_size(path, ec) == 0) {
      report.warnings.push_back(path + ": empty (no sample before the recorder stopped)");
      TopicSummary sum;
      sum.id = t.id;
      report.topics.push_back(sum);
      continue;
    }
    const auto add = [&](auto rec) {
      rec.summary.id = t.id;
      report.topics.push_back(rec.summary);
      report.warnings.insert(report.warnings.end(), rec.warnings.begin(), rec.warnings.end());
    };
    // Glove and wrist files through their readers (every check a replay makes); the other
    // topics: the header and every number.
    if (t.id == TopicId::kGlove) {
      Recording<RecordedGlove> rec = load_glove(path);
      detail::refuse_refused_gloves(rec);
      add(std::move(rec));
      continue;
    }
    if (t.id == TopicId::kWrist) {
      Recording<RecordedWrist> rec = load_wrist(path);
      detail::refuse_refused_wrists(rec);
      add(std::move(rec));
      continue;
    }
    csv::Reader in(path);
    in.expect_columns(with_header({}), false);
    struct Row {
      RecordedHeader header;
    };
    std::vector<Row> rows;
    while (const csv::Row* row = in.next()) {
      rows.push_back({header_of(*row)});
      for (std::size_t c = kHeaderColumns.size(); c < row->size(); ++c) {
        if (text_columns.count(in.columns()[c]) == 0) (void)row->number<double>(c);
      }
    }
    add(finish(in, std::move(rows), manifest));
  }
  return report;
}

}  // namespace teleop::session
