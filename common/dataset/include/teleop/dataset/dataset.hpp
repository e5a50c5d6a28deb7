#pragma once
// A labelled data set of paper 2 (docs/dataset.md): a folder holding a recorded session of a
// joint_angles20 glove (manifest.yaml, glove.csv: docs/session.md) and two more files,
//
//   DIR/labels.csv    kind,gesture,level,repetition,first_seq,last_seq,m0,...,m11
//                     one row per label; first_seq..last_seq (inclusive) are the header seq
//                     numbers of the glove.csv samples it covers
//   DIR/dataset.yaml  format teleop-dataset, version 1, status (collecting | complete),
//                     operator, hand size, glove model, created (UTC), the labels per kind
//
// Kinds of label: `classifier` (one motion of `gesture` 1..3 from open to closed),
// `progress` (a hold of `gesture` at `level` 0, 0.2, ..., 1), `direct` (the operator matched
// the hand's motor setting m0..m11, each in [0, 1]).
//
// Writing is crash-safe: every file is written whole or not at all (write_file_atomic), and
// dataset.yaml with `status: complete` last, so a data set whose writer stopped half way has
// no dataset.yaml, or one that says `collecting`, and is refused by read_dataset.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace teleop::dataset {

inline constexpr int kFormatVersion = 1;
inline constexpr std::size_t kAngles = 20;  // glove joint angles, rad (GLOVE_JOINT_ANGLES20)
inline constexpr std::size_t kMotors = 12;  // ADAPT motor commands, each 0..1
inline constexpr int kGestures = 3;         // gesture ids 1 power, 2 semi-power, 3 precision
/// The six levels a progress hold is labelled with.
inline constexpr std::array<double, 6> kLevels{0.0, 0.2, 0.4, 0.6, 0.8, 1.0};

using Angles = std::array<double, kAngles>;
using Motors = std::array<double, kMotors>;

enum class Kind { kClassifier, kProgress, kDirect };
/// "classifier", "progress", "direct".
std::string_view kind_name(Kind k);

struct Label {
  Kind kind = Kind::kClassifier;
  int gesture = 0;     // 1..3 for classifier and progress labels; 0 (empty in the file) for direct
  double level = 0.0;  // progress: one of kLevels; 0 (empty in the file) otherwise
  int repetition = 0;  // the collector's count (from 1), at least 0; for information
  std::uint64_t first_seq = 0;  // the first and last glove sample covered, inclusive
  std::uint64_t last_seq = 0;
  Motors motors{};       // direct: the hand's motor setting the operator matched; else unused
  std::size_t line = 0;  // its line in labels.csv when read (0 when made in memory)
};

/// One glove sample of the session, as the data set uses it.
struct GloveRow {
  std::uint64_t seq = 0;      // header seq, strictly increasing in a data set
  std::int64_t stamp_ns = 0;  // header stamp, CLOCK_REALTIME ns
  std::int64_t recv_ns = 0;   // when the recorder received it, CLOCK_REALTIME ns
  int performed = 0;          // what a synthetic operator performed (0 for a person)
  Angles angles{};            // rad
  std::size_t line = 0;       // its line in glove.csv when read
};

struct Counts {
  std::size_t classifier = 0;
  std::size_t progress = 0;
  std::size_t direct = 0;
  bool operator==(const Counts&) const = default;
};
Counts count(std::span<const Label> labels);

/// What dataset.yaml says besides its format, status and counts.
struct Info {
  std::string operator_name;             // the key of leave-one-operator-out; [A-Za-z0-9._-]+
  std::optional<double> hand_length_cm;  // wrist crease to middle fingertip, cm
  std::optional<double> hand_width_cm;   // across the knuckles, cm
  std::string created;                   // UTC, "2026-12-16T18:00:00Z"
  std::string notes;                     // free text, may be empty
};

struct Dataset {
  std::string dir;  // the folder it was read from (empty when made in memory)
  Info info;
  std::vector<GloveRow> glove;  // in file order, seq strictly increasing
  std::vector<Label> labels;    // in file order
  /// The glove rows `label` covers (first_seq..last_seq): a contiguous part of `glove`, empty
  /// when no row lies in the range.
  std::span<const GloveRow> samples(const Label& label) const;
};

/// True when `name` is a valid operator name: 1..64 of A-Z a-z 0-9 . _ -, not YAML's null
/// ("null", "Null", "NULL").
bool valid_operator_name(std::string_view name);
/// The UTC time `realtime_ns` as dataset.yaml writes `created`: "2026-12-16T18:00:00Z".
std::string utc_text(std::int64_t realtime_ns);

// ---- Writing ----

/// Writes the whole data set `d` into `dir` (which must not exist, or be an empty folder):
/// glove.csv and the session's manifest.yaml (docs/session.md; the glove rows with their
/// stamps, receive times and `source`), labels.csv, then dataset.yaml with status complete.
/// Every file whole or absent (write_file_atomic).
/// @throws teleop::Error naming the path, before anything is written when the operator name,
/// the glove seqs (not strictly increasing) or a label (gesture, level, repetition, seq order,
/// motor values, no glove sample in its range) is not valid. The rules about the whole set
/// (overlaps, class sizes) are read_dataset's.
void write_dataset(const std::string& dir, const Dataset& d, const std::string& source);

/// For a collector that records the glove session itself (teleop::session::SessionWriter in
/// the same folder): labels.csv, whole (write_file_atomic).
void write_labels(const std::string& dir, std::span<const Label> labels);
enum class Status { kCollecting, kComplete };
/// dataset.yaml, whole (write_file_atomic): `collecting` while labels are gathered, then
/// `complete` once the session is finished and labels.csv written.
void write_dataset_yaml(const std::string& dir, const Info& info, const Counts& counts,
                        Status status);

// ---- Reading ----

/// What read_dataset asks of a data set's classes (docs/dataset.md).
struct Limits {
  std::size_t min_classifier_samples = 10;  // glove samples of classifier motions per gesture
  std::size_t min_progress_levels = 2;      // distinct levels held per gesture
  std::size_t min_direct_pairs = 2;         // direct labels
};

/// Reads and checks the data set in `dir`: dataset.yaml (format, version, status complete,
/// operator, glove model joint_angles20, counts matching labels.csv), the session (its
/// manifest complete, glove.csv of model joint_angles20 with 20 values a row and seq strictly
/// increasing, read by teleop::session's reader with all its checks), labels.csv (header,
/// kinds, numbers, levels, motor values, seq ranges present in glove.csv, no two labels
/// sharing a sample, finite angles in every labelled sample) and the classes (`limits`).
/// @throws teleop::InputError "FILE:LINE: what" or teleop::Error "FILE: what" naming the file.
Dataset read_dataset(const std::string& dir, const Limits& limits = {});

/// Reads and checks each of `dirs` (read_dataset), in order, and refuses a data set given
/// twice: the same folder under another path (a symbolic link, "a/./b"), or a copy of one
/// (the same operator, glove samples and stamps), which would count its samples twice and,
/// in leave-one-operator-out, put a held-out operator's samples into the training.
/// @throws what read_dataset throws, or teleop::Error "DIR: the same data set as OTHER, given
/// twice (...)" naming both.
std::vector<Dataset> read_datasets(std::span<const std::string> dirs, const Limits& limits = {});

// ---- Recovering a killed collection ----

struct Recovery {
  std::size_t glove_samples = 0;  // glove rows kept
  bool cut_row = false;           // the last row was cut in two by the kill: dropped
  std::size_t labels_found = 0;   // in labels.csv
  std::size_t labels_kept = 0;    // of those, the ones whose samples are all in glove.csv
};
/// Finishes a data set whose collector stopped before the end (killed, a power cut):
/// dataset.yaml says `collecting`, the session's manifest `recording`. Keeps the glove rows
/// that reached the disk (a last row cut in two is dropped), the labels whose samples are all
/// among them, and writes the manifest complete, labels.csv, then dataset.yaml complete.
/// Does not check the classes: read_dataset does, after.
/// @throws teleop::Error / InputError naming the file when the folder is not such a data set
/// (no dataset.yaml, already complete, a session or labels file the readers refuse).
Recovery recover_dataset(const std::string& dir);

// ---- From labels to training samples (docs/dataset.md, "Training samples") ----

/// The samples a set of data sets gives each model, in data set order, then label order.
struct TrainingSet {
  // Classifier: every glove sample of every classifier motion.
  std::vector<Angles> classifier_x;
  std::vector<int> classifier_gesture;
  std::vector<double> classifier_progress;  // position in the motion: 0 first .. 1 last (by seq)
  // Progress regression: one sample per hold, the mean of its glove samples.
  std::vector<Angles> progress_x;
  std::vector<int> progress_gesture;
  std::vector<double> progress_level;
  // Direct mapping: one pair per direct label, the mean of its glove samples.
  std::vector<Angles> direct_x;
  std::vector<Motors> direct_y;

  /// Adds the samples of `d`.
  void append(const Dataset& d);
};

/// The mean of `rows`' angles (rows must not be empty).
Angles mean_angles(std::span<const GloveRow> rows);
/// Where `row` lies in the motion `rows` (by seq): 0 at the first sample, 1 at the last.
double position_in_motion(std::span<const GloveRow> rows, const GloveRow& row);

}  // namespace teleop::dataset
