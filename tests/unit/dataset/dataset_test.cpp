// The labelled data set: what is written reads back exactly, the session part is a session
// teleop::session reads without a warning, the labels reduce to the training samples
// docs/dataset.md describes, and every refusal names the file, the line and what is wrong.

#include "teleop/dataset/dataset.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "teleop/core/error.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dataset/simulated.hpp"
#include "teleop/session/session.hpp"

namespace teleop::dataset {
namespace {

namespace fs = std::filesystem;

std::string fresh_dir(const std::string& name) {
  const std::string dir =
      ::testing::TempDir() + "/dataset_" + std::to_string(::getpid()) + "_" + name;
  fs::remove_all(dir);
  return dir;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc);
  out << text;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string l; std::getline(s, l);) out.push_back(l);
  return out;
}

std::string joined(const std::vector<std::string>& ls) {
  std::string t;
  for (const auto& l : ls) t += l + "\n";
  return t;
}

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> f;
  std::string cur;
  for (const char c : line) {
    if (c == ',') {
      f.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  f.push_back(cur);
  return f;
}

std::string row(const std::vector<std::string>& f) {
  std::string s;
  for (std::size_t i = 0; i < f.size(); ++i) s += (i ? "," : "") + f[i];
  return s;
}

SimulatedProtocol small_protocol() {
  SimulatedProtocol p;
  p.classifier_repetitions = 2;
  p.classifier_samples = 12;  // 6 per motion, 12 per gesture
  p.progress_repetitions = 1;
  p.direct_pairs = 3;
  p.hold_samples = 2;
  p.rest_samples = 1;
  return p;
}

Dataset small_dataset(std::uint64_t seed = 5) {
  synthetic::GestureOperatorConfig op;
  op.seed = seed;
  op.hand = {20.4, 11.0};
  return simulate_dataset(op, small_protocol(), 1'800'000'000'000'000'000LL);
}

std::string written(const std::string& name) {
  const std::string dir = fresh_dir(name);
  write_dataset(dir, small_dataset(), "synthetic-5@simulated");
  return dir;
}

/// The 1-based line of labels.csv holding the first label of `kind`.
std::size_t first_line_of(const std::string& dir, const std::string& kind) {
  const auto ls = lines(read_text(dir + "/labels.csv"));
  for (std::size_t i = 1; i < ls.size(); ++i) {
    if (ls[i].rfind(kind + ",", 0) == 0) return i + 1;
  }
  return 0;
}

/// Sets field `column` of labels.csv's line `line` (1-based) to `value`.
void set_label_field(const std::string& dir, std::size_t line, std::size_t column,
                     const std::string& value) {
  auto ls = lines(read_text(dir + "/labels.csv"));
  auto f = fields(ls[line - 1]);
  f[column] = value;
  ls[line - 1] = row(f);
  write_text(dir + "/labels.csv", joined(ls));
}

void replace_in(const std::string& path, const std::string& from, const std::string& to) {
  std::string t = read_text(path);
  const auto at = t.find(from);
  ASSERT_NE(at, std::string::npos) << from << " not in " << path;
  t.replace(at, from.size(), to);
  write_text(path, t);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

std::string read_error(const std::string& dir, const Limits& limits = {}) {
  return error_of([&] { (void)read_dataset(dir, limits); });
}

TEST(Datasets, TheSameDataSetGivenTwiceIsRefusedNamingBothPaths) {
  const std::string a = written("twice_a");
  const std::string b = fresh_dir("twice_b");
  write_dataset(b, small_dataset(6), "synthetic-6@simulated");
  // Two data sets, each once: read in order.
  const std::vector<std::string> two{a, b};
  const std::vector<Dataset> sets = read_datasets(two);
  ASSERT_EQ(sets.size(), 2u);
  EXPECT_EQ(sets[0].dir, a);
  EXPECT_EQ(sets[1].dir, b);

  // The same folder, as given and under another path.
  const std::vector<std::string> same{a, b, a};
  EXPECT_EQ(error_of([&] { (void)read_datasets(same); }),
            a + ": the same data set as " + a +
                ", given twice (the same folder): each data set counts once");
  const std::string link = fresh_dir("twice_link");
  fs::create_directory_symlink(a, link);
  const std::vector<std::string> linked{a, link + "/."};
  EXPECT_EQ(error_of([&] { (void)read_datasets(linked); }),
            link + "/.: the same data set as " + a +
                ", given twice (the same folder): each data set counts once");

  // A copy under another name.
  const std::string copy = fresh_dir("twice_copy");
  fs::copy(a, copy, fs::copy_options::recursive);
  const std::vector<std::string> copied{a, copy};
  EXPECT_EQ(error_of([&] { (void)read_datasets(copied); }),
            copy + ": the same data set as " + a +
                ", given twice (a copy: the same operator, glove samples and stamps): each data "
                "set counts once");
  fs::remove(link);
}

TEST(Dataset, WhatIsWrittenReadsBackExactly) {
  const Dataset d = small_dataset();
  const std::string dir = fresh_dir("roundtrip");
  write_dataset(dir, d, "synthetic-5@simulated");
  const Dataset r = read_dataset(dir);
  EXPECT_EQ(r.dir, dir);
  EXPECT_EQ(r.info.operator_name, "synthetic-5");
  EXPECT_EQ(r.info.hand_length_cm, 20.4);
  EXPECT_EQ(r.info.hand_width_cm, 11.0);
  EXPECT_EQ(r.info.created, d.info.created);
  EXPECT_EQ(r.info.notes, d.info.notes);
  ASSERT_EQ(r.glove.size(), d.glove.size());
  for (std::size_t i = 0; i < d.glove.size(); ++i) {
    EXPECT_EQ(r.glove[i].seq, d.glove[i].seq);
    EXPECT_EQ(r.glove[i].stamp_ns, d.glove[i].stamp_ns);
    EXPECT_EQ(r.glove[i].recv_ns, d.glove[i].recv_ns);
    EXPECT_EQ(r.glove[i].performed, d.glove[i].performed);
    EXPECT_EQ(r.glove[i].angles, d.glove[i].angles) << "row " << i;
  }
  ASSERT_EQ(r.labels.size(), d.labels.size());
  for (std::size_t i = 0; i < d.labels.size(); ++i) {
    EXPECT_EQ(r.labels[i].kind, d.labels[i].kind);
    EXPECT_EQ(r.labels[i].gesture, d.labels[i].gesture);
    EXPECT_EQ(r.labels[i].level, d.labels[i].level);
    EXPECT_EQ(r.labels[i].repetition, d.labels[i].repetition);
    EXPECT_EQ(r.labels[i].first_seq, d.labels[i].first_seq);
    EXPECT_EQ(r.labels[i].last_seq, d.labels[i].last_seq);
    if (d.labels[i].kind == Kind::kDirect) {
      EXPECT_EQ(r.labels[i].motors, d.labels[i].motors);
    }
    EXPECT_EQ(r.labels[i].line, i + 2);
  }
  EXPECT_EQ(count(r.labels), (Counts{6, 18, 3}));
  EXPECT_FALSE(fs::exists(dir + "/dataset.yaml.tmp"));
}

TEST(Dataset, ItsSessionIsOneTheSessionReadersReadWithoutAWarning) {
  const std::string dir = written("session");
  const session::SessionReport report = session::inspect(dir);
  EXPECT_EQ(report.status, "complete");
  EXPECT_TRUE(report.warnings.empty()) << report.warnings.front();
  ASSERT_EQ(report.topics.size(), 1u);
  EXPECT_EQ(report.topics[0].samples, small_dataset().glove.size());
}

TEST(Dataset, LabelsFileHasTheBindingHeaderAndEmptyFieldsWhereAKindHasNone) {
  const std::string dir = written("layout");
  const auto ls = lines(read_text(dir + "/labels.csv"));
  EXPECT_EQ(ls[0],
            "kind,gesture,level,repetition,first_seq,last_seq,m0,m1,m2,m3,m4,m5,m6,m7,m8,m9,m10,"
            "m11");
  EXPECT_EQ(ls[1], "classifier,1,,1,1,6,,,,,,,,,,,,");
  const auto progress = fields(ls[first_line_of(dir, "progress") - 1]);
  EXPECT_EQ(progress[1], "1");
  EXPECT_EQ(progress[2], "0");
  EXPECT_EQ(progress[6], "");
  const auto direct = fields(ls[first_line_of(dir, "direct") - 1]);
  EXPECT_EQ(direct[1], "");
  EXPECT_EQ(direct[2], "");
  EXPECT_NE(direct[17], "");
  const std::string yaml = read_text(dir + "/dataset.yaml");
  for (const char* key :
       {"format: teleop-dataset\n", "version: 1\n", "status: complete\n", "operator: synthetic-5\n",
        "glove_model: joint_angles20\n", "hand_length_cm: 20.4\n", "classifier: 6\n",
        "progress: 18\n", "direct: 3\n"}) {
    EXPECT_NE(yaml.find(key), std::string::npos) << key << " in\n" << yaml;
  }
}

TEST(Dataset, LabelsReduceToTheTrainingSamplesTheDocumentationDescribes) {
  const Dataset d = small_dataset();
  TrainingSet t;
  t.append(d);
  // Classifier: every sample of every motion, its progress its position in the motion.
  ASSERT_EQ(t.classifier_x.size(), 36u);
  EXPECT_EQ(t.classifier_progress[0], 0.0);
  EXPECT_EQ(t.classifier_progress[5], 1.0);
  EXPECT_DOUBLE_EQ(t.classifier_progress[1], 0.2);
  EXPECT_EQ(t.classifier_x[0], d.glove[1].angles);  // seq 0 is rest, no label
  EXPECT_EQ(t.classifier_gesture.front(), 1);
  EXPECT_EQ(t.classifier_gesture.back(), 3);
  // Progress and direct: one sample per label, the mean of its glove samples.
  ASSERT_EQ(t.progress_x.size(), 18u);
  const Label& hold = d.labels[6];
  ASSERT_EQ(hold.kind, Kind::kProgress);
  const auto rows = d.samples(hold);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_DOUBLE_EQ(t.progress_x[0][7], (rows[0].angles[7] + rows[1].angles[7]) / 2.0);
  EXPECT_EQ(t.progress_level[0], 0.0);
  EXPECT_EQ(t.progress_level[5], 1.0);
  ASSERT_EQ(t.direct_x.size(), 3u);
  EXPECT_EQ(t.direct_y[0], d.labels[24].motors);
}

TEST(Dataset, TheSimulatedOperatorIsNamedBySeedAndDeterministic) {
  const Dataset a = small_dataset(9);
  const Dataset b = small_dataset(9);
  EXPECT_EQ(a.info.operator_name, "synthetic-9");
  ASSERT_EQ(a.glove.size(), b.glove.size());
  for (std::size_t i = 0; i < a.glove.size(); ++i) EXPECT_EQ(a.glove[i].angles, b.glove[i].angles);
  EXPECT_NE(small_dataset(10).glove[3].angles, a.glove[3].angles);
}

TEST(Dataset, WritingRefusesAFolderThatIsNotEmpty) {
  const std::string dir = written("notempty");
  EXPECT_EQ(error_of([&] { write_dataset(dir, small_dataset(), "x"); }),
            dir + ": the folder is not empty; choose a new data set folder");
}

TEST(Dataset, WritingRefusesABadLabelNamingIt) {
  Dataset d = small_dataset();
  d.labels[24].motors[3] = 1.5;
  const std::string dir = fresh_dir("badwrite");
  EXPECT_EQ(error_of([&] { write_dataset(dir, d, "x"); }),
            dir + ": label 25: m3 1.5, expected a finite motor command in [0, 1]");
  EXPECT_FALSE(fs::exists(dir + "/dataset.yaml"));
}

TEST(Dataset, AFolderWithoutDatasetYamlIsNotADataSet) {
  const std::string dir = written("nodatasetyaml");
  fs::remove(dir + "/dataset.yaml");
  EXPECT_EQ(read_error(dir), dir + "/dataset.yaml: missing: " + dir +
                                 " is not a data set (or its writer stopped before the end)");
}

TEST(Dataset, ADataSetStillCollectingIsRefused) {
  const std::string dir = written("collecting");
  const Dataset d = read_dataset(dir);
  write_dataset_yaml(dir, d.info, count(d.labels), Status::kCollecting);
  EXPECT_EQ(read_error(dir),
            dir +
                "/dataset.yaml:4: status: got 'collecting', expected complete (the data set is "
                "still being collected, or its collector stopped before the end; it is not used: "
                "teleop-dataset recover " + dir + " finishes a killed collection)");
}

TEST(Dataset, AKilledCollectionIsRecoveredWithWhatReachedTheDisk) {
  // What a collector killed mid-way leaves: the manifest still recording, dataset.yaml
  // collecting, a glove row cut in two, and a last label naming samples not on disk.
  const std::string dir = written("killed");
  const Dataset whole = read_dataset(dir);
  write_dataset_yaml(dir, whole.info, count(whole.labels), Status::kCollecting);
  replace_in(dir + "/manifest.yaml", "status: complete", "status: recording");
  auto glove = lines(read_text(dir + "/glove.csv"));
  const std::uint64_t last_seq = std::stoull(fields(glove.back())[1]);
  write_text(dir + "/glove.csv", joined(glove) + glove.back().substr(0, 25));  // the cut row
  auto labels = lines(read_text(dir + "/labels.csv"));
  auto beyond = fields(labels.back());
  beyond[4] = std::to_string(last_seq + 5);
  beyond[5] = std::to_string(last_seq + 9);
  labels.push_back(row(beyond));
  write_text(dir + "/labels.csv", joined(labels));
  EXPECT_NE(read_error(dir).find("teleop-dataset recover " + dir), std::string::npos);

  const Recovery r = recover_dataset(dir);
  EXPECT_TRUE(r.cut_row);
  EXPECT_EQ(r.glove_samples, whole.glove.size());
  EXPECT_EQ(r.labels_found, whole.labels.size() + 1);
  EXPECT_EQ(r.labels_kept, whole.labels.size());
  const Dataset back = read_dataset(dir);
  EXPECT_EQ(back.glove.size(), whole.glove.size());
  ASSERT_EQ(back.labels.size(), whole.labels.size());
  EXPECT_EQ(back.labels.back().last_seq, whole.labels.back().last_seq);
  EXPECT_NE(read_text(dir + "/manifest.yaml").find("status: complete"), std::string::npos);
  EXPECT_NE(error_of([&] { (void)recover_dataset(dir); }).find("nothing to recover"),
            std::string::npos);
  EXPECT_NE(error_of([&] { (void)recover_dataset(fresh_dir("none")); }).find("missing"),
            std::string::npos);
}

TEST(Dataset, AGloveModelOtherThanJointAngles20IsRefused) {
  const std::string dir = written("glovemodel");
  replace_in(dir + "/dataset.yaml", "glove_model: joint_angles20", "glove_model: cyberglove_raw22");
  EXPECT_EQ(read_error(dir), dir +
                                 "/dataset.yaml:8: glove_model: got 'cyberglove_raw22', expected "
                                 "joint_angles20 (paper 2's 20 glove joint angles, rad)");
  const std::string dir2 = written("glovemodel_csv");
  std::string glove = read_text(dir2 + "/glove.csv");
  for (std::size_t at; (at = glove.find(",joint_angles20,")) != std::string::npos;) {
    glove.replace(at, 16, ",cyberglove_raw22,");
  }
  write_text(dir2 + "/glove.csv", glove);
  EXPECT_EQ(read_error(dir2), dir2 +
                                  "/glove.csv:2: column 'model': got 'cyberglove_raw22', "
                                  "expected joint_angles20 (a data set's glove gives paper 2's "
                                  "20 joint angles in rad)");
}

TEST(Dataset, AnUnknownKindIsRefused) {
  const std::string dir = written("kind");
  set_label_field(dir, 2, 0, "grasp");
  EXPECT_EQ(read_error(dir), dir +
                                 "/labels.csv:2: column 'kind': got 'grasp', expected "
                                 "classifier, progress or direct");
}

TEST(Dataset, ABadNumberIsRefused) {
  const std::string dir = written("number");
  set_label_field(dir, 3, 4, "12x");
  EXPECT_EQ(read_error(dir),
            dir + "/labels.csv:3: column 'first_seq': got '12x', expected a non-negative integer");
  const std::string dir2 = written("gesture");
  set_label_field(dir2, 2, 1, "4");
  EXPECT_EQ(read_error(dir2), dir2 +
                                  "/labels.csv:2: column 'gesture': got '4', expected a "
                                  "gesture id 1, 2 or 3 (power, semi-power, precision)");
}

TEST(Dataset, ALevelOffTheSixLevelsIsRefused) {
  const std::string dir = written("level");
  const std::size_t line = first_line_of(dir, "progress");
  set_label_field(dir, line, 2, "0.5");
  EXPECT_EQ(read_error(dir), dir + "/labels.csv:" + std::to_string(line) +
                                 ": column 'level': got '0.5', expected one of the levels 0, "
                                 "0.2, 0.4, 0.6, 0.8, 1");
  const std::string dir2 = written("level_classifier");
  set_label_field(dir2, 2, 2, "0.2");
  EXPECT_EQ(read_error(dir2), dir2 +
                                  "/labels.csv:2: column 'level': got '0.2', expected empty "
                                  "(only a progress label has a level)");
}

TEST(Dataset, MotorValuesOutsideZeroToOneOrNotFiniteAreRefused) {
  for (const std::string value : {"1.5", "-0.1", "nan", "inf"}) {
    const std::string dir = written("motor" + std::to_string(value.size()) + value.substr(0, 1));
    const std::size_t line = first_line_of(dir, "direct");
    set_label_field(dir, line, 9, value);
    EXPECT_EQ(read_error(dir), dir + "/labels.csv:" + std::to_string(line) +
                                   ": column 'm3': got '" + value +
                                   "', expected a finite motor command in [0, 1]");
  }
}

TEST(Dataset, ASeqRangeNotInTheGloveFileIsRefused) {
  const std::string dir = written("range");
  const std::uint64_t last = small_dataset().glove.back().seq;
  set_label_field(dir, 2, 5, "999999");
  EXPECT_EQ(read_error(dir), dir +
                                 "/labels.csv:2: last_seq 999999 is not the seq of a sample in "
                                 "glove.csv (glove.csv's samples run from seq 0 to " +
                                 std::to_string(last) + ")");
  const std::string dir2 = written("reversed");
  set_label_field(dir2, 2, 4, "7");
  EXPECT_EQ(read_error(dir2), dir2 + "/labels.csv:2: first_seq 7 is after last_seq 6");
}

TEST(Dataset, TwoLabelsSharingAGloveSampleAreRefused) {
  const std::string dir = written("overlap");
  set_label_field(dir, 3, 4, "6");  // the second motion starts at the first one's last sample
  EXPECT_EQ(read_error(dir), dir +
                                 "/labels.csv:3: seqs 6..13 overlap the label on line 2 (seqs "
                                 "1..6): a glove sample belongs to one label at most");
}

TEST(Dataset, AClassWithTooFewSamplesIsRefused) {
  const std::string dir = written("few");
  Limits limits;
  limits.min_classifier_samples = 13;
  EXPECT_EQ(read_error(dir, limits), dir +
                                         "/labels.csv: gesture 1 (power) has 12 classifier "
                                         "samples, expected at least 13");
  limits = {};
  limits.min_direct_pairs = 4;
  EXPECT_EQ(read_error(dir, limits), dir + "/labels.csv: 3 direct labels, expected at least 4");
  limits = {};
  limits.min_progress_levels = 7;
  EXPECT_EQ(read_error(dir, limits),
            dir +
                "/labels.csv: gesture 1 (power) is held at 6 progress levels, expected at "
                "least 7 (its progress regression needs distinct levels)");
}

TEST(Dataset, CountsThatDisagreeWithTheLabelsAreRefused) {
  const std::string dir = written("counts");
  replace_in(dir + "/dataset.yaml", "direct: 3", "direct: 4");
  EXPECT_EQ(read_error(dir), dir +
                                 "/dataset.yaml: counts: 6 classifier, 18 progress, 4 direct "
                                 "labels, but " +
                                 dir +
                                 "/labels.csv holds 6 classifier, 18 "
                                 "progress, 3 direct (the two files are of different data sets?)");
}

TEST(Dataset, AnUnknownKeyOrAnotherFormatIsRefused) {
  const std::string dir = written("unknown");
  replace_in(dir + "/dataset.yaml", "glove_model:", "hand: big\nglove_model:");
  EXPECT_EQ(read_error(dir),
            dir +
                "/dataset.yaml:8: unknown key 'hand' (a data set of version 1 has format, "
                "version, status, operator, hand_length_cm, hand_width_cm, glove_model, "
                "created, counts, notes)");
  const std::string dir2 = written("version");
  replace_in(dir2 + "/dataset.yaml", "version: 1", "version: 2");
  EXPECT_EQ(read_error(dir2), dir2 +
                                  "/dataset.yaml:3: version: got '2', expected 1 (the version "
                                  "of the format this teleop-dds reads)");
}

TEST(Dataset, AGloveRecordingThatDidNotFinishIsRefused) {
  const std::string dir = written("recording");
  replace_in(dir + "/manifest.yaml", "status: complete", "status: recording");
  EXPECT_EQ(read_error(dir), dir +
                                 "/manifest.yaml: status: got 'recording', expected complete "
                                 "(the glove recording did not finish; a data set whose "
                                 "collector was killed: teleop-dataset recover " + dir + ")");
}

TEST(Dataset, ANonFiniteAngleInALabelledSampleIsRefused) {
  const std::string dir = written("nan");
  auto ls = lines(read_text(dir + "/glove.csv"));
  auto f = fields(ls[2]);  // line 3: seq 1, the first classifier motion's first sample
  f[7 + 4] = "nan";
  ls[2] = row(f);
  write_text(dir + "/glove.csv", joined(ls));
  EXPECT_EQ(read_error(dir), dir +
                                 "/glove.csv:3: column 'v4': got 'nan', expected a finite angle "
                                 "(rad): the sample is in the label on line 2 of " +
                                 dir + "/labels.csv");
}

TEST(Dataset, AGloveFileWhoseSeqDoesNotIncreaseIsRefused) {
  const std::string dir = written("seq");
  auto ls = lines(read_text(dir + "/glove.csv"));
  auto f = fields(ls[3]);  // line 4: seq 2 -> 1
  f[1] = "1";
  ls[3] = row(f);
  write_text(dir + "/glove.csv", joined(ls));
  EXPECT_EQ(read_error(dir), dir +
                                 "/glove.csv:4: seq 1 is not above the previous row's 1 (a data "
                                 "set's glove.csv holds one recording of one glove, seq "
                                 "strictly increasing)");
}

TEST(Dataset, ACollectorsLiveSessionPlusItsLabelsIsADataSetOnceComplete) {
  // What a collector does: record the glove with the session writer, say `collecting`, then
  // write the labels and `complete` once the session is finished.
  const std::string dir = fresh_dir("collector");
  Info info;
  info.operator_name = "alice";
  info.created = "2026-12-16T18:00:00Z";
  std::vector<Label> labels;
  const auto label = [&](Kind kind, int gesture, double level, std::uint64_t first,
                         std::uint64_t last) {
    Label l;
    l.kind = kind;
    l.gesture = gesture;
    l.level = level;
    l.repetition = 1;
    l.first_seq = first;
    l.last_seq = last;
    l.motors.fill(0.25);
    labels.push_back(l);
  };
  for (int g = 1; g <= 3; ++g) {
    const auto base = static_cast<std::uint64_t>(5 * (g - 1));
    label(Kind::kClassifier, g, 0.0, base, base + 4);
    label(Kind::kProgress, g, 0.0, 15 + 2 * (g - 1), 15 + 2 * (g - 1));
    label(Kind::kProgress, g, 1.0, 16 + 2 * (g - 1), 16 + 2 * (g - 1));
  }
  label(Kind::kDirect, 0, 0.0, 21, 22);
  {
    session::SessionWriter w(dir, {"host", "default.xml", "0.0.0", 0, {session::TopicId::kGlove}});
    write_dataset_yaml(dir, info, count(labels), Status::kCollecting);
    for (std::uint64_t seq = 0; seq < 24; ++seq) {
      GloveSample s;
      s.header().seq(static_cast<std::uint32_t>(seq));
      const std::int64_t now = realtime_ns();
      s.header().stamp_ns(now);
      s.header().origin_stamp_ns(now);
      s.header().source("glove@lab");
      s.model(GLOVE_JOINT_ANGLES20);
      s.values(std::vector<double>(20, 0.01 * static_cast<double>(seq)));
      w.add(s, now);
    }
    w.finish();
  }
  Limits limits;
  limits.min_classifier_samples = 5;
  limits.min_direct_pairs = 1;
  EXPECT_NE(read_error(dir, limits).find("status: got 'collecting'"), std::string::npos);
  write_labels(dir, labels);
  write_dataset_yaml(dir, info, count(labels), Status::kComplete);
  const Dataset d = read_dataset(dir, limits);
  EXPECT_EQ(d.info.operator_name, "alice");
  EXPECT_EQ(d.glove.size(), 24u);
  EXPECT_EQ(count(d.labels), (Counts{3, 6, 1}));
  EXPECT_EQ(d.samples(d.labels.back()).size(), 2u);
}

TEST(Dataset, AnOperatorNameIsOneOfLettersDigitsDotsDashesAndUnderscores) {
  EXPECT_TRUE(valid_operator_name("alice"));
  EXPECT_TRUE(valid_operator_name("P01_day-2.b"));
  EXPECT_FALSE(valid_operator_name(""));
  EXPECT_FALSE(valid_operator_name("al ice"));
  EXPECT_FALSE(valid_operator_name("a,b"));
  EXPECT_FALSE(valid_operator_name("null"));
  EXPECT_FALSE(valid_operator_name(std::string(65, 'a')));
}

}  // namespace
}  // namespace teleop::dataset
