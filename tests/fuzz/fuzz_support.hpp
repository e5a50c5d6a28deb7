#pragma once
// What every fuzz target shares: the invariant check and scratch files.
//
// A fuzz target checks more than "no crash": FUZZ_CHECK states an invariant of accepted input
// (a config that loads also round-trips, an assembled joint vector has the configured length
// and values in range, ...). A broken invariant prints the condition and aborts, which
// libFuzzer reports as a crash with the input that caused it.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#define FUZZ_CHECK(condition)                                                                      \
  do {                                                                                             \
    if (!(condition)) {                                                                            \
      std::fprintf(stderr, "fuzz invariant broken: %s (%s:%d)\n", #condition, __FILE__, __LINE__); \
      std::abort();                                                                                \
    }                                                                                              \
  } while (false)

namespace teleop::fuzz {

/// Aborts with the exception's text: for exceptions a parser must never let out.
[[noreturn]] inline void unexpected(const std::exception& e, const char* what) {
  std::fprintf(stderr, "fuzz: unexpected %s escaped: %s\n", what, e.what());
  std::abort();
}

/// A folder of this process's own under the temp directory (TMPDIR, else /tmp), created on
/// first use and emptied by nothing: the targets overwrite the same few files each run.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d =
        std::filesystem::temp_directory_path() / ("teleop-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

/// Writes `bytes` to `path` (truncating it).
inline void write_file(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  FUZZ_CHECK(out.good());
}

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The fuzzer's bytes as text.
inline std::string_view text_of(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

/// Splits `text` at every line that is exactly `separator` (the line breaks around it go).
inline std::vector<std::string_view> split_parts(std::string_view text,
                                                 std::string_view separator) {
  std::vector<std::string_view> parts;
  const std::string marker = "\n" + std::string(separator) + "\n";
  std::size_t start = 0;
  while (true) {
    const std::size_t at = text.find(marker, start);
    if (at == std::string_view::npos) {
      parts.push_back(text.substr(start));
      return parts;
    }
    parts.push_back(text.substr(start, at + 1 - start));  // keeps the part's last line break
    start = at + marker.size();
  }
}

}  // namespace teleop::fuzz
