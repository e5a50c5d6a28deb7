#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "teleop/core/error.hpp"
#include "teleop/core/log.hpp"
#include "count.hpp"
#include "teleop/session/session.hpp"

namespace teleop::session {
namespace {

constexpr std::array<const char*, 5> kHeaderColumns{"recv_ns", "seq", "stamp_ns",
                                                    "origin_stamp_ns", "source"};

void expect_columns(const CsvTable& t, const std::vector<std::string>& expected) {
  if (t.columns.size() < expected.size()) {
    throw InputError(t.path, 1,
                     "expected at least " + std::to_string(expected.size()) + " columns (" +
                         expected.front() + ",...," + expected.back() + "), got " +
                         std::to_string(t.columns.size()));
  }
  for (std::size_t i = 0; i < expected.size(); ++i) {
    if (t.columns[i] != expected[i]) {
      throw InputError(t.path, 1, "column " + std::to_string(i + 1) + " should be '" +
                                      expected[i] + "', got '" + t.columns[i] + "'");
    }
  }
}

std::vector<std::string> with_header(std::initializer_list<const char*> rest) {
  std::vector<std::string> c(kHeaderColumns.begin(), kHeaderColumns.end());
  c.insert(c.end(), rest.begin(), rest.end());
  return c;
}

/// Reads row `r` of `t`, naming file, line and column on a bad field.
class RowReader {
 public:
  RowReader(const CsvTable& t, std::size_t r) : t_(t), r_(r) {}
  template <typename T>
  T number(std::size_t col) const {
    T v{};
    if (!parse_field(t_.rows[r_][col], v)) bad(col, "a number");
    return v;
  }
  const std::string& text(std::size_t col) const { return t_.rows[r_][col]; }
  [[noreturn]] void bad(std::size_t col, const std::string& expected) const {
    throw InputError(t_.path, t_.lines[r_],
                     "column '" + t_.columns[col] + "': got '" + t_.rows[r_][col] +
                         "', expected " + expected);
  }
  RecordedHeader header() const {
    return {number<std::int64_t>(0), number<std::uint64_t>(1), number<std::int64_t>(2),
            number<std::int64_t>(3), text(4), t_.lines[r_]};
  }

 private:
  const CsvTable& t_;
  std::size_t r_;
};

CsvTable read_topic_table(const std::string& path) {
  CsvTable t = read_csv(path);
  if (t.truncated_line != 0) {
    log::warn(path, ":", t.truncated_line,
              ": the file ends inside this line (an interrupted recording or copy); read up to "
              "line ",
              t.truncated_line - 1);
  }
  return t;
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

const char* glove_model_name(GloveModel m) {
  return m == GLOVE_JOINT_ANGLES20 ? "joint_angles20" : "cyberglove_raw22";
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
  if (std::filesystem::is_directory(path, ec)) return true;
  std::ifstream in(path);
  std::string line;
  return std::getline(in, line) && line.rfind("recv_ns,", 0) == 0;
}

std::string topic_path(const std::string& path, TopicId id) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return path + "/" + info(id).file;
  return path;
}

std::vector<RecordedGlove> read_glove(const std::string& path) {
  const CsvTable t = read_topic_table(topic_path(path, TopicId::kGlove));
  expect_columns(t, with_header({"model", "performed"}));
  const std::size_t first_value = kHeaderColumns.size() + 2;
  for (std::size_t c = first_value; c < t.columns.size(); ++c) {
    if (t.columns[c] != "v" + std::to_string(c - first_value)) {
      throw InputError(t.path, 1, "column " + std::to_string(c + 1) + " should be 'v" +
                                      std::to_string(c - first_value) + "', got '" +
                                      t.columns[c] + "'");
    }
  }
  std::vector<RecordedGlove> out;
  out.reserve(t.rows.size());
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const RowReader row(t, r);
    RecordedGlove g;
    g.header = row.header();
    const std::string& model = row.text(5);
    if (model == "cyberglove_raw22") {
      g.model = GLOVE_CYBERGLOVE_RAW22;
    } else if (model == "joint_angles20") {
      g.model = GLOVE_JOINT_ANGLES20;
    } else {
      row.bad(5, "cyberglove_raw22 or joint_angles20");
    }
    g.performed = row.number<int>(6);
    for (std::size_t c = first_value; c < t.columns.size(); ++c) {
      g.values.push_back(row.number<double>(c));
    }
    out.push_back(std::move(g));
  }
  return out;
}

std::vector<RecordedWrist> read_wrist(const std::string& path) {
  const CsvTable t = read_topic_table(topic_path(path, TopicId::kWrist));
  expect_columns(t, with_header({"px", "py", "pz", "qw", "qx", "qy", "qz", "deadman"}));
  std::vector<RecordedWrist> out;
  out.reserve(t.rows.size());
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const RowReader row(t, r);
    RecordedWrist w;
    w.header = row.header();
    for (std::size_t i = 0; i < 3; ++i) w.position[i] = row.number<double>(5 + i);
    for (std::size_t i = 0; i < 4; ++i) w.orientation[i] = row.number<double>(8 + i);
    const int deadman = row.number<int>(12);
    if (deadman != 0 && deadman != 1) row.bad(12, "0 or 1");
    w.deadman = deadman == 1;
    out.push_back(w);
  }
  return out;
}

SessionReport inspect(const std::string& dir) {
  const std::string manifest_path = dir + "/manifest.yaml";
  YAML::Node manifest;
  try {
    manifest = YAML::LoadFile(manifest_path);
  } catch (const YAML::BadFile&) {
    throw Error(manifest_path + ": cannot open (is " + dir + " a session folder?)");
  } catch (const YAML::Exception& e) {
    throw InputError(manifest_path, static_cast<std::size_t>(e.mark.line + 1), e.msg);
  }
  if (!manifest.IsMap() || !manifest["format"] ||
      manifest["format"].as<std::string>("") != "teleop-session") {
    throw Error(manifest_path + ": format: expected teleop-session");
  }
  SessionReport report;
  report.status = manifest["status"] ? manifest["status"].as<std::string>("?") : "?";
  if (report.status != "complete") {
    report.warnings.push_back(manifest_path + ": status " + report.status +
                              ": the recorder did not finish (killed?); files hold every row up "
                              "to its last flush");
  }
  const std::set<std::string> text_columns{"source", "model", "mode", "status"};
  for (const TopicInfo& t : kTopics) {
    const std::string path = dir + "/" + t.file;
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) continue;
    TopicSummary sum;
    sum.id = t.id;
    if (std::filesystem::file_size(path, ec) == 0) {
      report.warnings.push_back(path + ": empty (no sample before the recorder stopped)");
      report.topics.push_back(sum);
      continue;
    }
    const CsvTable table = read_csv(path);
    expect_columns(table, with_header({}));
    if (table.truncated_line != 0) {
      report.warnings.push_back(path + ":" + std::to_string(table.truncated_line) +
                                ": the file ends inside this line");
    }
    detail::RowCounter counter;
    for (std::size_t r = 0; r < table.rows.size(); ++r) {
      const RowReader row(table, r);
      const RecordedHeader h = row.header();
      for (std::size_t c = kHeaderColumns.size(); c < table.columns.size(); ++c) {
        if (text_columns.count(table.columns[c]) == 0) (void)row.number<double>(c);
      }
      counter.count(sum, h.source, h.seq, h.recv_ns);
    }
    report.topics.push_back(sum);
  }
  return report;
}

}  // namespace teleop::session
