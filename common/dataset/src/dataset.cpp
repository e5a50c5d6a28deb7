#include "teleop/dataset/dataset.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "teleop/config/yaml.hpp"
#include "teleop/core/error.hpp"
#include "teleop/core/file.hpp"
#include "teleop/core/format.hpp"
#include "teleop/core/log.hpp"
#include "teleop/csv/csv.hpp"
#include "teleop/session/session.hpp"

namespace teleop::dataset {
namespace {

namespace fs = std::filesystem;

constexpr const char* kLabelsFile = "labels.csv";
constexpr const char* kDatasetFile = "dataset.yaml";
constexpr const char* kLevelsText = "one of the levels 0, 0.2, 0.4, 0.6, 0.8, 1";

std::vector<std::string> label_columns() {
  std::vector<std::string> c{"kind", "gesture", "level", "repetition", "first_seq", "last_seq"};
  for (std::size_t m = 0; m < kMotors; ++m) c.push_back("m" + std::to_string(m));
  return c;
}

const char* gesture_text(int g) {
  switch (g) {
    case 1:
      return "power";
    case 2:
      return "semi-power";
    case 3:
      return "precision";
  }
  return "?";
}

/// The index of `level` in kLevels, if it is one of them (within 1e-9: "0.6" and 3 / 5 are
/// the same level).
std::optional<std::size_t> level_index(double level) {
  for (std::size_t i = 0; i < kLevels.size(); ++i) {
    if (std::abs(level - kLevels[i]) <= 1e-9) return i;
  }
  return std::nullopt;
}

// What makes one label valid, apart from where it lies in glove.csv; `fail` names the place.
using Fail = std::function<void(const std::string&)>;

void check_label(const Label& l, const Fail& fail) {
  const bool direct = l.kind == Kind::kDirect;
  if (!direct && (l.gesture < 1 || l.gesture > kGestures)) {
    fail("gesture " + std::to_string(l.gesture) + ", expected 1, 2 or 3");
  }
  if (direct && l.gesture != 0) fail("a direct label has no gesture");
  if (l.kind == Kind::kProgress && !level_index(l.level)) {
    fail("level " + format_double(l.level) + ", expected " + kLevelsText);
  }
  if (l.repetition < 0) fail("repetition " + std::to_string(l.repetition) + ", expected >= 0");
  if (l.first_seq > l.last_seq) {
    fail("first_seq " + std::to_string(l.first_seq) + " is after last_seq " +
         std::to_string(l.last_seq));
  }
  if (direct) {
    for (std::size_t m = 0; m < kMotors; ++m) {
      if (!std::isfinite(l.motors[m]) || l.motors[m] < 0.0 || l.motors[m] > 1.0) {
        fail("m" + std::to_string(m) + " " + format_double(l.motors[m]) +
             ", expected a finite motor command in [0, 1]");
      }
    }
  }
}

std::size_t line_of(const YAML::Node& n) {
  return n.Mark().is_null() ? 1 : static_cast<std::size_t>(n.Mark().line + 1);
}

[[noreturn]] void bad_key(const std::string& path, const YAML::Node& n, const std::string& key,
                          const std::string& expected) {
  const std::string value = n.IsScalar() ? csv::quote_value(n.Scalar()) : "a non-scalar value";
  throw InputError(path, line_of(n), key + ": got " + value + ", expected " + expected);
}

YAML::Node required(const std::string& path, const YAML::Node& root, const std::string& key,
                    const std::string& expected) {
  const YAML::Node n = root[key];
  if (!n) throw InputError(path, 1, key + ": missing, expected " + expected);
  return n;
}

template <typename T>
T integer_key(const std::string& path, const YAML::Node& n, const std::string& key,
              const std::string& expected) {
  T v{};
  if (!n.IsScalar() || !csv::parse_field(n.Scalar(), v)) bad_key(path, n, key, expected);
  return v;
}

/// Reads dataset.yaml; returns the info and the counts it states.
/// The whole file at `path`. @throws teleop::Error naming it when it cannot be read.
std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the file (" + open_failure(path) + ")");
  std::ostringstream out;
  out << in.rdbuf();
  if (in.bad()) throw Error(path + ": read error");
  return out.str();
}

/// `collecting_ok`: a data set still `collecting` is read too; `status` then says which.
std::pair<Info, Counts> read_dataset_yaml(const std::string& dir, bool collecting_ok = false,
                                          std::string* status_out = nullptr) {
  const std::string path = dir + "/" + kDatasetFile;
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    throw Error(path + ": missing: " + dir +
                " is not a data set (or its writer stopped before the end)");
  }
  const std::string text = config::read_yaml_text(path);
  YAML::Node root;
  try {
    root = config::parse_plain_yaml(text, path);
  } catch (const YAML::Exception& e) {
    throw InputError(path, static_cast<std::size_t>(e.mark.line + 1), e.msg);
  }
  if (!root.IsMap()) throw InputError(path, 1, "expected a map of keys (format, version, ...)");
  const std::set<std::string> known{"format",         "version",       "status",      "operator",
                                    "hand_length_cm", "hand_width_cm", "glove_model", "created",
                                    "counts",         "notes"};
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    if (known.count(key) == 0) {
      throw InputError(path, line_of(kv.first),
                       "unknown key '" + key +
                           "' (a data set of version 1 has format, version, status, operator, "
                           "hand_length_cm, hand_width_cm, glove_model, created, counts, notes)");
    }
  }
  const YAML::Node format = required(path, root, "format", "teleop-dataset");
  if (!format.IsScalar() || format.Scalar() != "teleop-dataset") {
    bad_key(path, format, "format", "teleop-dataset");
  }
  const std::string version_text =
      std::to_string(kFormatVersion) + " (the version of the format this teleop-dds reads)";
  const YAML::Node version = required(path, root, "version", version_text);
  if (integer_key<int>(path, version, "version", version_text) != kFormatVersion) {
    bad_key(path, version, "version", version_text);
  }
  const YAML::Node status = required(path, root, "status", "complete");
  if (status.IsScalar() && status.Scalar() == "collecting" && !collecting_ok) {
    bad_key(path, status, "status",
            "complete (the data set is still being collected, or its collector stopped "
            "before the end; it is not used: teleop-dataset recover " + dir +
                " finishes a killed collection)");
  }
  if (!status.IsScalar() || (status.Scalar() != "complete" &&
                              !(collecting_ok && status.Scalar() == "collecting"))) {
    bad_key(path, status, "status", "complete (or collecting, which is refused)");
  }
  if (status_out != nullptr) *status_out = status.Scalar();
  Info info;
  const std::string name_text = "an operator name of 1 to 64 characters A-Z a-z 0-9 . _ -";
  const YAML::Node op = required(path, root, "operator", name_text);
  if (!op.IsScalar() || !valid_operator_name(op.Scalar())) {
    bad_key(path, op, "operator", name_text);
  }
  info.operator_name = op.Scalar();
  for (const char* key : {"hand_length_cm", "hand_width_cm"}) {
    const YAML::Node n = root[key];
    if (!n) continue;
    double v = 0.0;
    const std::string expected = "a size in cm, above 0 and at most 100";
    if (!n.IsScalar() || !csv::parse_field(n.Scalar(), v) || !std::isfinite(v) || v <= 0.0 ||
        v > 100.0) {
      bad_key(path, n, key, expected);
    }
    (std::string(key) == "hand_length_cm" ? info.hand_length_cm : info.hand_width_cm) = v;
  }
  const std::string glove_text = "joint_angles20 (paper 2's 20 glove joint angles, rad)";
  const YAML::Node glove = required(path, root, "glove_model", glove_text);
  if (!glove.IsScalar() || glove.Scalar() != "joint_angles20") {
    bad_key(path, glove, "glove_model", glove_text);
  }
  const YAML::Node created = required(path, root, "created", "a UTC time");
  if (!created.IsScalar() || created.Scalar().empty())
    bad_key(path, created, "created", "a UTC time");
  info.created = created.Scalar();
  if (const YAML::Node notes = root["notes"]) {
    if (!notes.IsScalar()) bad_key(path, notes, "notes", "text");
    info.notes = notes.Scalar();
  }
  const std::string counts_text = "a map of classifier, progress and direct label counts";
  const YAML::Node counts = required(path, root, "counts", counts_text);
  if (!counts.IsMap()) bad_key(path, counts, "counts", counts_text);
  for (const auto& kv : counts) {
    const std::string key = kv.first.Scalar();
    if (key != "classifier" && key != "progress" && key != "direct") {
      throw InputError(path, line_of(kv.first),
                       "counts: unknown kind '" + key + "' (classifier, progress, direct)");
    }
  }
  Counts c;
  const auto count_of = [&](const char* kind) {
    const std::string key = std::string("counts: ") + kind;
    const YAML::Node n = required(path, counts, kind, "a count of labels");
    return integer_key<std::uint64_t>(path, n, key, "a count of labels (an integer >= 0)");
  };
  c.classifier = count_of("classifier");
  c.progress = count_of("progress");
  c.direct = count_of("direct");
  return {info, c};
}

std::vector<GloveRow> glove_rows(const session::Recording<session::RecordedGlove>& rec);

std::vector<GloveRow> read_glove(const std::string& dir) {
  const session::Manifest manifest = session::read_manifest(dir);
  if (manifest.status != "complete") {
    throw Error(manifest.path + ": status: got '" + manifest.status +
                "', expected complete (the glove recording did not finish; a data set whose "
                "collector was killed: teleop-dataset recover " + dir + ")");
  }
  session::Recording<session::RecordedGlove> rec = session::load_glove(dir);
  for (const std::string& w : rec.warnings) log::warn(w);
  return glove_rows(rec);
}

std::vector<GloveRow> glove_rows(const session::Recording<session::RecordedGlove>& rec) {
  std::vector<GloveRow> out;
  out.reserve(rec.samples.size());
  for (const session::RecordedGlove& g : rec.samples) {
    if (g.model != GLOVE_JOINT_ANGLES20) {
      throw InputError(rec.path, g.header.line,
                       std::string("column 'model': got '") + session::glove_model_name(g.model) +
                           "', expected joint_angles20 (a data set's glove gives paper 2's 20 "
                           "joint angles in rad)");
    }
    if (g.values.size() != kAngles) {
      throw InputError(
          rec.path, g.header.line,
          std::to_string(g.values.size()) + " values, expected 20 (v0..v19, joint_angles20)");
    }
    if (!out.empty() && g.header.seq <= out.back().seq) {
      throw InputError(rec.path, g.header.line,
                       "seq " + std::to_string(g.header.seq) + " is not above the previous row's " +
                           std::to_string(out.back().seq) +
                           " (a data set's glove.csv holds one recording of one glove, seq "
                           "strictly increasing)");
    }
    GloveRow r;
    r.seq = g.header.seq;
    r.stamp_ns = g.header.stamp_ns;
    r.recv_ns = g.header.recv_ns;
    r.performed = g.performed;
    std::copy(g.values.begin(), g.values.end(), r.angles.begin());
    r.line = g.header.line;
    out.push_back(r);
  }
  return out;
}

std::vector<Label> read_labels(const std::string& dir) {
  csv::Reader in(dir + "/" + kLabelsFile);
  in.expect_columns(label_columns(), true);
  std::vector<Label> out;
  while (const csv::Row* row = in.next()) {
    Label l;
    l.line = row->line();
    const std::string& kind = row->text(0);
    if (kind == "classifier") {
      l.kind = Kind::kClassifier;
    } else if (kind == "progress") {
      l.kind = Kind::kProgress;
    } else if (kind == "direct") {
      l.kind = Kind::kDirect;
    } else {
      row->bad(0, "classifier, progress or direct");
    }
    const bool direct = l.kind == Kind::kDirect;
    if (direct) {
      if (!row->text(1).empty()) row->bad(1, "empty (a direct label has no gesture)");
    } else {
      l.gesture = row->number<int>(1);
      if (l.gesture < 1 || l.gesture > kGestures) {
        row->bad(1, "a gesture id 1, 2 or 3 (power, semi-power, precision)");
      }
    }
    if (l.kind == Kind::kProgress) {
      const double level = row->finite(2);
      const auto i = level_index(level);
      if (!i) row->bad(2, kLevelsText);
      l.level = kLevels[*i];
    } else if (!row->text(2).empty()) {
      row->bad(2, "empty (only a progress label has a level)");
    }
    l.repetition = row->number<int>(3);
    if (l.repetition < 0) row->bad(3, "an integer >= 0");
    l.first_seq = row->number<std::uint64_t>(4);
    l.last_seq = row->number<std::uint64_t>(5);
    if (l.first_seq > l.last_seq) {
      row->fail("first_seq " + std::to_string(l.first_seq) + " is after last_seq " +
                std::to_string(l.last_seq));
    }
    for (std::size_t m = 0; m < kMotors; ++m) {
      const std::size_t col = 6 + m;
      if (!direct) {
        if (!row->text(col).empty()) row->bad(col, "empty (only a direct label has motor values)");
        continue;
      }
      if (row->text(col).empty()) row->bad(col, "a motor command in [0, 1]");
      const double v = row->number<double>(col);
      if (!std::isfinite(v) || v < 0.0 || v > 1.0)
        row->bad(col, "a finite motor command in [0, 1]");
      l.motors[m] = v;
    }
    out.push_back(l);
  }
  if (in.cut_line() != 0) {
    // labels.csv is written whole; a cut one was damaged after it was written.
    throw InputError(in.path(), in.cut_line(),
                     "the file ends inside this line (labels.csv is written whole: the data set "
                     "was damaged after it was written)");
  }
  return out;
}

/// Checks where the labels lie in glove.csv: both ends are samples of it, no glove sample in
/// two labels, the samples' angles finite, a classifier motion of at least 2 samples.
void check_ranges(const Dataset& d, const std::string& labels_path, const std::string& glove_path) {
  const auto has = [&](std::uint64_t seq) {
    const auto it = std::lower_bound(d.glove.begin(), d.glove.end(), seq,
                                     [](const GloveRow& r, std::uint64_t s) { return r.seq < s; });
    return it != d.glove.end() && it->seq == seq;
  };
  const std::string span_text = d.glove.empty() ? std::string(" (glove.csv holds no sample)")
                                                : " (glove.csv's samples run from seq " +
                                                      std::to_string(d.glove.front().seq) + " to " +
                                                      std::to_string(d.glove.back().seq) + ")";
  for (const Label& l : d.labels) {
    for (const auto& [name, seq] :
         {std::pair{"first_seq", l.first_seq}, {"last_seq", l.last_seq}}) {
      if (!has(seq)) {
        throw InputError(labels_path, l.line,
                         std::string(name) + " " + std::to_string(seq) +
                             " is not the seq of a sample in glove.csv" + span_text);
      }
    }
    const auto rows = d.samples(l);
    if (l.kind == Kind::kClassifier && rows.size() < 2) {
      throw InputError(labels_path, l.line,
                       "a classifier motion covers " + std::to_string(rows.size()) +
                           " glove sample, expected at least 2 (open to closed)");
    }
    for (const GloveRow& r : rows) {
      for (std::size_t j = 0; j < kAngles; ++j) {
        if (!std::isfinite(r.angles[j])) {
          throw InputError(glove_path, r.line,
                           "column 'v" + std::to_string(j) + "': got '" +
                               format_double(r.angles[j]) +
                               "', expected a finite angle (rad): the sample is in the label "
                               "on line " +
                               std::to_string(l.line) + " of " + labels_path);
        }
      }
    }
  }
  std::vector<const Label*> sorted;
  for (const Label& l : d.labels) sorted.push_back(&l);
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const Label* a, const Label* b) { return a->first_seq < b->first_seq; });
  for (std::size_t i = 1; i < sorted.size(); ++i) {
    const Label& a = *sorted[i - 1];
    const Label& b = *sorted[i];
    if (b.first_seq <= a.last_seq) {
      const Label& later = a.line > b.line ? a : b;
      const Label& other = a.line > b.line ? b : a;
      throw InputError(labels_path, later.line,
                       "seqs " + std::to_string(later.first_seq) + ".." +
                           std::to_string(later.last_seq) + " overlap the label on line " +
                           std::to_string(other.line) + " (seqs " +
                           std::to_string(other.first_seq) + ".." + std::to_string(other.last_seq) +
                           "): a glove sample belongs to one label at most");
    }
  }
}

void check_classes(const Dataset& d, const Limits& limits, const std::string& labels_path) {
  std::array<std::size_t, kGestures> classifier{};
  std::array<std::set<double>, kGestures> levels{};
  std::size_t direct = 0;
  for (const Label& l : d.labels) {
    switch (l.kind) {
      case Kind::kClassifier:
        classifier[static_cast<std::size_t>(l.gesture - 1)] += d.samples(l).size();
        break;
      case Kind::kProgress:
        levels[static_cast<std::size_t>(l.gesture - 1)].insert(l.level);
        break;
      case Kind::kDirect:
        ++direct;
        break;
    }
  }
  for (int g = 1; g <= kGestures; ++g) {
    const auto gi = static_cast<std::size_t>(g - 1);
    const std::string name = "gesture " + std::to_string(g) + " (" + gesture_text(g) + ")";
    if (classifier[gi] < limits.min_classifier_samples) {
      throw Error(labels_path + ": " + name + " has " + std::to_string(classifier[gi]) +
                  " classifier samples, expected at least " +
                  std::to_string(limits.min_classifier_samples));
    }
    if (levels[gi].size() < limits.min_progress_levels) {
      throw Error(labels_path + ": " + name + " is held at " + std::to_string(levels[gi].size()) +
                  " progress levels, expected at least " +
                  std::to_string(limits.min_progress_levels) +
                  " (its progress regression needs distinct levels)");
    }
  }
  if (direct < limits.min_direct_pairs) {
    throw Error(labels_path + ": " + std::to_string(direct) + " direct labels, expected at least " +
                std::to_string(limits.min_direct_pairs));
  }
}

std::string glove_csv_text(const Dataset& d, const std::string& source) {
  std::string text = "recv_ns,seq,stamp_ns,origin_stamp_ns,source,model,performed";
  for (std::size_t i = 0; i < kAngles; ++i) text += ",v" + std::to_string(i);
  text += '\n';
  for (const GloveRow& r : d.glove) {
    csv::append_number(text, r.recv_ns);
    text += ',';
    csv::append_number(text, r.seq);
    text += ',';
    csv::append_number(text, r.stamp_ns);
    text += ',';
    csv::append_number(text, r.stamp_ns);
    text += ',';
    csv::append_text(text, source);
    text += ",joint_angles20,";
    csv::append_number(text, static_cast<std::int64_t>(r.performed));
    for (const double v : r.angles) {
      text += ',';
      csv::append_number(text, v);
    }
    text += '\n';
  }
  return text;
}

// The session's manifest as teleop::session's writer writes a complete one (docs/session.md),
// for a session of the glove topic only.
std::string manifest_text(const Dataset& d, std::int64_t start_ns) {
  const std::int64_t end_ns = d.glove.empty() ? start_ns : d.glove.back().recv_ns;
  std::uint64_t lost = 0, gaps = 0;
  for (std::size_t i = 1; i < d.glove.size(); ++i) {
    const std::uint64_t jump = d.glove[i].seq - d.glove[i - 1].seq;
    if (jump > 1) {
      lost += jump - 1;
      ++gaps;
    }
  }
  session::TopicSummary s;
  s.samples = d.glove.size();
  s.first_recv_ns = d.glove.empty() ? 0 : d.glove.front().recv_ns;
  s.last_recv_ns = end_ns;
  YAML::Emitter y;
  y << YAML::BeginMap;
  y << YAML::Key << "format" << YAML::Value << "teleop-session";
  y << YAML::Key << "version" << YAML::Value << session::kFormatVersion;
  y << YAML::Key << "status" << YAML::Value << "complete";
  y << YAML::Key << "created" << YAML::Value << utc_text(start_ns);
  y << YAML::Key << "start_ns" << YAML::Value << start_ns;
  y << YAML::Key << "duration_s" << YAML::Value << static_cast<double>(end_ns - start_ns) * 1e-9;
  y << YAML::Key << "host" << YAML::Value << "teleop-dataset";
  y << YAML::Key << "domain" << YAML::Value << 0;
  y << YAML::Key << "qos" << YAML::Value << "";
  y << YAML::Key << "teleop_version" << YAML::Value << "";
  y << YAML::Key << "topics" << YAML::Value << YAML::BeginSeq;
  const session::TopicInfo& t = session::info(session::TopicId::kGlove);
  y << YAML::BeginMap;
  y << YAML::Key << "topic" << YAML::Value << t.topic;
  y << YAML::Key << "type" << YAML::Value << t.type;
  y << YAML::Key << "file" << YAML::Value << t.file;
  y << YAML::Key << "samples" << YAML::Value << s.samples;
  y << YAML::Key << "lost" << YAML::Value << lost;
  y << YAML::Key << "gaps" << YAML::Value << gaps;
  y << YAML::Key << "width_mismatch" << YAML::Value << 0;
  y << YAML::Key << "rate_hz" << YAML::Value << s.rate_hz();
  y << YAML::EndMap;
  y << YAML::EndSeq << YAML::EndMap;
  return "# teleop-dds session (docs/session.md)\n" + std::string(y.c_str()) + "\n";
}

}  // namespace

std::string_view kind_name(Kind k) {
  switch (k) {
    case Kind::kClassifier:
      return "classifier";
    case Kind::kProgress:
      return "progress";
    case Kind::kDirect:
      return "direct";
  }
  return "?";
}

Counts count(std::span<const Label> labels) {
  Counts c;
  for (const Label& l : labels) {
    switch (l.kind) {
      case Kind::kClassifier:
        ++c.classifier;
        break;
      case Kind::kProgress:
        ++c.progress;
        break;
      case Kind::kDirect:
        ++c.direct;
        break;
    }
  }
  return c;
}

std::span<const GloveRow> Dataset::samples(const Label& label) const {
  const auto lo = std::lower_bound(glove.begin(), glove.end(), label.first_seq,
                                   [](const GloveRow& r, std::uint64_t s) { return r.seq < s; });
  const auto hi = std::upper_bound(glove.begin(), glove.end(), label.last_seq,
                                   [](std::uint64_t s, const GloveRow& r) { return s < r.seq; });
  if (hi <= lo) return {};
  return {&*lo, static_cast<std::size_t>(hi - lo)};
}

bool valid_operator_name(std::string_view name) {
  if (name.empty() || name.size() > 64) return false;
  // YAML reads these as null, not as a name.
  if (name == "null" || name == "Null" || name == "NULL") return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' ||
           c == '_' || c == '-';
  });
}

std::string utc_text(std::int64_t realtime_ns) {
  const auto t = static_cast<std::time_t>(realtime_ns / 1'000'000'000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

void write_labels(const std::string& dir, std::span<const Label> labels) {
  std::string text;
  for (const std::string& c : label_columns()) text += (text.empty() ? "" : ",") + c;
  text += '\n';
  for (const Label& l : labels) {
    text += kind_name(l.kind);
    text += ',';
    if (l.kind != Kind::kDirect) text += std::to_string(l.gesture);
    text += ',';
    if (l.kind == Kind::kProgress) csv::append_number(text, l.level);
    text += ',';
    text += std::to_string(l.repetition);
    text += ',';
    csv::append_number(text, l.first_seq);
    text += ',';
    csv::append_number(text, l.last_seq);
    for (const double m : l.motors) {
      text += ',';
      if (l.kind == Kind::kDirect) csv::append_number(text, m);
    }
    text += '\n';
  }
  write_file_atomic(dir + "/" + kLabelsFile, text);
}

void write_dataset_yaml(const std::string& dir, const Info& info, const Counts& counts,
                        Status status) {
  YAML::Emitter y;
  y << YAML::BeginMap;
  y << YAML::Key << "format" << YAML::Value << "teleop-dataset";
  y << YAML::Key << "version" << YAML::Value << kFormatVersion;
  y << YAML::Key << "status" << YAML::Value
    << (status == Status::kComplete ? "complete" : "collecting");
  y << YAML::Key << "operator" << YAML::Value << info.operator_name;
  if (info.hand_length_cm) {
    y << YAML::Key << "hand_length_cm" << YAML::Value << format_double(*info.hand_length_cm);
  }
  if (info.hand_width_cm) {
    y << YAML::Key << "hand_width_cm" << YAML::Value << format_double(*info.hand_width_cm);
  }
  y << YAML::Key << "glove_model" << YAML::Value << "joint_angles20";
  y << YAML::Key << "created" << YAML::Value << info.created;
  y << YAML::Key << "counts" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "classifier" << YAML::Value << counts.classifier;
  y << YAML::Key << "progress" << YAML::Value << counts.progress;
  y << YAML::Key << "direct" << YAML::Value << counts.direct;
  y << YAML::EndMap;
  if (!info.notes.empty()) y << YAML::Key << "notes" << YAML::Value << info.notes;
  y << YAML::EndMap;
  write_file_atomic(dir + "/" + kDatasetFile, "# teleop-dds labelled data set (docs/dataset.md)\n" +
                                                  std::string(y.c_str()) + "\n");
}

void write_dataset(const std::string& dir, const Dataset& d, const std::string& source) {
  if (!valid_operator_name(d.info.operator_name)) {
    throw Error(dir + ": operator '" + d.info.operator_name +
                "': expected 1 to 64 characters A-Z a-z 0-9 . _ -");
  }
  for (std::size_t i = 1; i < d.glove.size(); ++i) {
    if (d.glove[i].seq <= d.glove[i - 1].seq) {
      throw Error(dir + ": glove sample " + std::to_string(i) + ": seq " +
                  std::to_string(d.glove[i].seq) + " is not above the previous one's");
    }
  }
  for (std::size_t i = 0; i < d.labels.size(); ++i) {
    check_label(d.labels[i], [&](const std::string& what) {
      throw Error(dir + ": label " + std::to_string(i + 1) + ": " + what);
    });
    if (d.samples(d.labels[i]).empty()) {
      throw Error(dir + ": label " + std::to_string(i + 1) + ": no glove sample in seqs " +
                  std::to_string(d.labels[i].first_seq) + ".." +
                  std::to_string(d.labels[i].last_seq));
    }
  }
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw Error(dir + ": exists and is not a folder");
    if (!fs::is_empty(dir, ec)) {
      throw Error(dir + ": the folder is not empty; choose a new data set folder");
    }
  } else if (!fs::create_directories(dir, ec)) {
    throw Error(dir + ": cannot create the data set folder: " + ec.message());
  }
  const std::int64_t start_ns = d.glove.empty() ? 0 : d.glove.front().recv_ns;
  write_file_atomic(dir + "/glove.csv", glove_csv_text(d, source));
  write_file_atomic(dir + "/manifest.yaml", manifest_text(d, start_ns));
  write_labels(dir, d.labels);
  write_dataset_yaml(dir, d.info, count(d.labels), Status::kComplete);
}

Dataset read_dataset(const std::string& dir, const Limits& limits) {
  Dataset d;
  d.dir = dir;
  const std::string yaml_path = dir + "/" + kDatasetFile;
  const auto [info, stated] = read_dataset_yaml(dir);
  d.info = info;
  d.glove = read_glove(dir);
  const std::string labels_path = dir + "/" + kLabelsFile;
  d.labels = read_labels(dir);
  check_ranges(d, labels_path, dir + "/glove.csv");
  const Counts found = count(d.labels);
  if (!(found == stated)) {
    const auto text = [](const Counts& c) {
      return std::to_string(c.classifier) + " classifier, " + std::to_string(c.progress) +
             " progress, " + std::to_string(c.direct) + " direct";
    };
    throw Error(yaml_path + ": counts: " + text(stated) + " labels, but " + labels_path +
                " holds " + text(found) + " (the two files are of different data sets?)");
  }
  check_classes(d, limits, labels_path);
  return d;
}

std::vector<Dataset> read_datasets(std::span<const std::string> dirs, const Limits& limits) {
  std::vector<Dataset> sets;
  sets.reserve(dirs.size());
  for (const std::string& dir : dirs) {
    Dataset d = read_dataset(dir, limits);
    for (const Dataset& e : sets) {
      std::error_code ec;
      if (std::filesystem::equivalent(e.dir, d.dir, ec)) {
        throw Error(d.dir + ": the same data set as " + e.dir +
                    ", given twice (the same folder): each data set counts once");
      }
      // A copy under another name: the same operator, and the same glove samples, stamps
      // and labels. Two recordings never share their stamps.
      const auto same_rows = [](const GloveRow& a, const GloveRow& b) {
        return a.seq == b.seq && a.stamp_ns == b.stamp_ns && a.angles == b.angles;
      };
      if (e.info.operator_name == d.info.operator_name && e.glove.size() == d.glove.size() &&
          e.labels.size() == d.labels.size() &&
          std::equal(e.glove.begin(), e.glove.end(), d.glove.begin(), same_rows)) {
        throw Error(d.dir + ": the same data set as " + e.dir +
                    ", given twice (a copy: the same operator, glove samples and stamps): each "
                    "data set counts once");
      }
    }
    sets.push_back(std::move(d));
  }
  return sets;
}

Recovery recover_dataset(const std::string& dir) {
  const std::string yaml_path = dir + "/" + kDatasetFile;
  std::string status;
  const Info info = read_dataset_yaml(dir, true, &status).first;
  if (status == "complete") {
    throw Error(yaml_path + ": status: complete: the data set is finished, nothing to recover");
  }
  const session::Manifest manifest = session::read_manifest(dir);
  Recovery r;
  // The glove rows that reached the disk; a row the kill cut in two is dropped.
  const std::string glove_path = dir + "/glove.csv";
  std::string glove = file_text(glove_path);
  if (!glove.empty() && glove.back() != '\n') {
    glove.erase(glove.rfind('\n') == std::string::npos ? 0 : glove.rfind('\n') + 1);
    write_file_atomic(glove_path, glove);
    r.cut_row = true;
  }
  const session::Recording<session::RecordedGlove> rec = session::load_glove(dir);
  for (const std::string& w : rec.warnings) log::warn(w);
  Dataset d;
  d.dir = dir;
  d.info = info;
  d.glove = glove_rows(rec);
  r.glove_samples = d.glove.size();
  // The labels whose every sample is on disk (labels.csv is written whole, after the samples
  // it names were flushed; the last glove rows may still be missing when the kill came).
  std::error_code ec;
  std::vector<Label> labels;
  if (fs::exists(dir + "/" + kLabelsFile, ec)) labels = read_labels(dir);
  r.labels_found = labels.size();
  const std::uint64_t last_seq = d.glove.empty() ? 0 : d.glove.back().seq;
  for (const Label& l : labels) {
    if (!d.glove.empty() && l.last_seq <= last_seq) d.labels.push_back(l);
  }
  r.labels_kept = d.labels.size();
  // The manifest as a finished recording's, then the labels, then dataset.yaml: complete last.
  write_file_atomic(dir + "/manifest.yaml", manifest_text(d, manifest.start_ns));
  write_labels(dir, d.labels);
  write_dataset_yaml(dir, d.info, count(d.labels), Status::kComplete);
  return r;
}

Angles mean_angles(std::span<const GloveRow> rows) {
  Angles m{};
  for (const GloveRow& r : rows) {
    for (std::size_t j = 0; j < kAngles; ++j) m[j] += r.angles[j];
  }
  for (double& v : m) v /= static_cast<double>(rows.size());
  return m;
}

double position_in_motion(std::span<const GloveRow> rows, const GloveRow& row) {
  const std::uint64_t first = rows.front().seq;
  const std::uint64_t last = rows.back().seq;
  if (last == first) return 1.0;
  return static_cast<double>(row.seq - first) / static_cast<double>(last - first);
}

void TrainingSet::append(const Dataset& d) {
  for (const Label& l : d.labels) {
    const auto rows = d.samples(l);
    if (rows.empty()) continue;
    switch (l.kind) {
      case Kind::kClassifier:
        for (const GloveRow& r : rows) {
          classifier_x.push_back(r.angles);
          classifier_gesture.push_back(l.gesture);
          classifier_progress.push_back(position_in_motion(rows, r));
        }
        break;
      case Kind::kProgress:
        progress_x.push_back(mean_angles(rows));
        progress_gesture.push_back(l.gesture);
        progress_level.push_back(l.level);
        break;
      case Kind::kDirect:
        direct_x.push_back(mean_angles(rows));
        direct_y.push_back(l.motors);
        break;
    }
  }
}

}  // namespace teleop::dataset
