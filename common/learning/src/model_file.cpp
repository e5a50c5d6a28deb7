#include "teleop/learning/model_file.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "teleop/core/file.hpp"
#include "teleop/core/format.hpp"

namespace teleop::learning {
namespace {

constexpr std::string_view kMagic = "teleop-model";
constexpr std::string_view kEnd = "end fnv1a64 ";

std::string hex64(std::uint64_t v) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(v));
  return buffer;
}

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && line[i] == ' ') ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

}  // namespace

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

ModelWriter::ModelWriter(std::string_view kind) {
  text_ = std::string(kMagic) + " " + std::to_string(kModelFormatVersion) + " " +
          std::string(kind) + "\n";
}

void ModelWriter::record(std::string_view key, std::span<const double> values) {
  text_ += key;
  for (const double v : values) {
    text_ += ' ';
    append_double(text_, v, 17);
  }
  text_ += '\n';
}

void ModelWriter::record(std::string_view key, std::span<const long long> values) {
  text_ += key;
  for (const long long v : values) text_ += " " + std::to_string(v);
  text_ += '\n';
}

void ModelWriter::record(std::string_view key, std::string_view word) {
  text_ += std::string(key) + " " + std::string(word) + "\n";
}

std::string ModelWriter::finish() const {
  return text_ + std::string(kEnd) + hex64(fnv1a64(text_)) + "\n";
}

ModelReader::ModelReader(std::string text, std::string_view kind, std::string file)
    : text_(std::move(text)), file_(std::move(file)) {
  const std::string_view all(text_);
  if (all.substr(0, kMagic.size()) != kMagic) {
    fail("not a teleop model file (expected the first line '" + std::string(kMagic) + " " +
         std::to_string(kModelFormatVersion) + " " + std::string(kind) + "')");
  }
  // The closing line: the hash of everything before it. A cut file has none, or a wrong one.
  if (all.empty() || all.back() != '\n') fail("truncated (no closing 'end fnv1a64' line)");
  const std::size_t end_at = all.rfind('\n', all.size() - 2);
  const std::string_view last =
      end_at == std::string_view::npos ? all : all.substr(end_at + 1, all.size() - end_at - 2);
  if (end_at == std::string_view::npos || last.substr(0, kEnd.size()) != kEnd) {
    fail("truncated (no closing 'end fnv1a64' line)");
  }
  const std::string_view body = all.substr(0, end_at + 1);
  const std::string expected = hex64(fnv1a64(body));
  if (last.substr(kEnd.size()) != expected) {
    fail("corrupt: content hash " + expected + " does not match the recorded " +
         std::string(last.substr(kEnd.size())));
  }
  std::size_t start = 0;
  while (start < body.size()) {
    const std::size_t nl = body.find('\n', start);
    lines_.push_back(body.substr(start, nl - start));
    start = nl + 1;
  }
  const auto head = words(lines_.at(0));
  if (head.size() != 3 || head[0] != kMagic) fail("line 1: a malformed header");
  if (head[1] != std::to_string(kModelFormatVersion)) {
    fail("format version " + std::string(head[1]) + ", this build reads version " +
         std::to_string(kModelFormatVersion));
  }
  if (head[2] != kind) {
    fail("holds a '" + std::string(head[2]) + "' model, expected a '" + std::string(kind) +
         "' model");
  }
  at_ = 1;
}

std::vector<std::string_view> ModelReader::next(std::string_view key) {
  if (at_ >= lines_.size()) fail("ends before the record '" + std::string(key) + "'");
  auto w = words(lines_[at_]);
  ++at_;
  if (w.empty() || w[0] != key) {
    fail("line " + std::to_string(at_) + ": expected the record '" + std::string(key) + "', got '" +
         (w.empty() ? std::string() : std::string(w[0])) + "'");
  }
  w.erase(w.begin());
  return w;
}

std::vector<double> ModelReader::numbers(std::string_view key, std::size_t n) {
  const auto w = next(key);
  if (n != std::string_view::npos && w.size() != n) {
    fail("line " + std::to_string(at_) + ": '" + std::string(key) + "' has " +
         std::to_string(w.size()) + " values, expected " + std::to_string(n));
  }
  std::vector<double> out(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) {
    const auto [end, ec] = std::from_chars(w[i].data(), w[i].data() + w[i].size(), out[i]);
    if (ec != std::errc() || end != w[i].data() + w[i].size() || !std::isfinite(out[i])) {
      fail("line " + std::to_string(at_) + ": '" + std::string(key) + "' value " +
           std::to_string(i) + " is not a finite number: '" + std::string(w[i]) + "'");
    }
  }
  return out;
}

std::vector<long long> ModelReader::integers(std::string_view key, std::size_t n) {
  const auto w = next(key);
  if (n != std::string_view::npos && w.size() != n) {
    fail("line " + std::to_string(at_) + ": '" + std::string(key) + "' has " +
         std::to_string(w.size()) + " values, expected " + std::to_string(n));
  }
  std::vector<long long> out(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) {
    const auto [end, ec] = std::from_chars(w[i].data(), w[i].data() + w[i].size(), out[i]);
    if (ec != std::errc() || end != w[i].data() + w[i].size()) {
      fail("line " + std::to_string(at_) + ": '" + std::string(key) + "' value " +
           std::to_string(i) + " is not an integer: '" + std::string(w[i]) + "'");
    }
  }
  return out;
}

std::string ModelReader::word(std::string_view key) {
  const auto w = next(key);
  if (w.size() != 1) {
    fail("line " + std::to_string(at_) + ": '" + std::string(key) + "' needs one word");
  }
  return std::string(w[0]);
}

void ModelReader::finish() const {
  if (at_ != lines_.size()) {
    fail("line " + std::to_string(at_ + 1) + ": unexpected record after the model");
  }
}

void ModelReader::fail(const std::string& what) const { throw ModelError(file_, what); }

std::string read_model_text(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    // A FIFO or a device would block or never end; a folder is a mistyped path.
    throw ModelError(path, std::filesystem::exists(path, ec)
                               ? "cannot open the model file: not a regular file"
                               : "cannot open the model file (" + open_failure(path) + ")");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path, "cannot open the model file (" + open_failure(path) + ")");
  std::string text;
  char chunk[1 << 16];
  while (in) {
    in.read(chunk, sizeof chunk);
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxModelBytes) {
      throw ModelError(path, "the file is larger than the " + std::to_string(kMaxModelBytes) +
                                 " bytes a model file may be");
    }
  }
  if (in.bad()) throw ModelError(path, "cannot read the model file");
  return text;
}

void write_model_text(const std::string& path, const std::string& text) {
  write_file_atomic(path, text);
}

}  // namespace teleop::learning
