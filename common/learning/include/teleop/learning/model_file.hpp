#pragma once
// The model file format (docs/mapping.md, "Model files"). A model file is text, one record a
// line, space-separated:
//
//   teleop-model 1 KIND              magic, format version, what the file holds
//   KEY VALUE VALUE ...              records, in the order the KIND defines
//   end fnv1a64 HHHHHHHHHHHHHHHH      FNV-1a 64-bit hash of every byte before this line
//
// Numbers are written with 17 significant digits as %.17g writes them (teleop::format_double
// (v, 17)), so they read back as the same double and a model written
// twice from the same training is the same bytes. A reader checks the magic, the version, the
// kind and the hash before it parses any record, so a truncated or corrupted file is refused
// with a message naming the file; every record is then checked for its key and its count.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "teleop/core/error.hpp"

namespace teleop::learning {

/// A model file that cannot be used: "FILE: what".
class ModelError : public Error {
 public:
  ModelError(const std::string& file, const std::string& what) : Error(file + ": " + what) {}
};

constexpr int kModelFormatVersion = 1;

std::uint64_t fnv1a64(std::string_view bytes);

/// Builds the text of a model file.
class ModelWriter {
 public:
  explicit ModelWriter(std::string_view kind);
  void record(std::string_view key, std::span<const double> values);
  void record(std::string_view key, std::span<const long long> values);
  void record(std::string_view key, std::string_view word);
  /// The whole file, with its closing hash line.
  std::string finish() const;

 private:
  std::string text_;
};

/// Reads the records of a model file in order. The constructor checks the envelope.
class ModelReader {
 public:
  /// @throws ModelError when the magic, version, kind or hash is wrong or the file is cut.
  ModelReader(std::string text, std::string_view kind, std::string file);

  /// The next record, which must be `key` with exactly `n` numbers (any count if n is npos).
  /// @throws ModelError naming the line on a wrong key, count or number.
  std::vector<double> numbers(std::string_view key, std::size_t n);
  std::vector<long long> integers(std::string_view key, std::size_t n);
  std::string word(std::string_view key);
  /// @throws ModelError when records are left over.
  void finish() const;
  /// A ModelError about the file (for dimension checks across records).
  [[noreturn]] void fail(const std::string& what) const;

  const std::string& file() const { return file_; }

 private:
  std::vector<std::string_view> next(std::string_view key);

  std::string text_;
  std::string file_;
  std::vector<std::string_view> lines_;
  std::size_t at_ = 0;
};

/// Reads a whole file. @throws ModelError when it cannot be read.
std::string read_model_text(const std::string& path);
/// The largest model file read_model_text() takes (the shipped ones are below 1 MB; an SVM
/// of 100 000 support vectors is about 50 MB).
constexpr std::size_t kMaxModelBytes = std::size_t{64} << 20;
/// Writes `text` to `path` with teleop::write_file_atomic(): never half-written.
/// @throws Error when it cannot.
void write_model_text(const std::string& path, const std::string& text);

}  // namespace teleop::learning
