#include "teleop/core/format.hpp"

#include <charconv>
#include <system_error>

namespace teleop {
namespace {
// Enough for any double in the shortest form or with up to 17 significant digits
// ("-1.2345678901234567e-308" is 24 characters).
constexpr std::size_t kBufferSize = 64;
}  // namespace

void append_double(std::string& out, double v) {
  char buffer[kBufferSize];
  const auto res = std::to_chars(buffer, buffer + sizeof buffer, v);
  out.append(buffer, res.ptr);
}

void append_double(std::string& out, double v, int significant_digits) {
  char buffer[kBufferSize];
  const auto res = std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::general,
                                 significant_digits);
  out.append(buffer, res.ptr);
}

std::string format_double(double v) {
  std::string s;
  append_double(s, v);
  return s;
}

std::string format_double(double v, int significant_digits) {
  std::string s;
  append_double(s, v, significant_digits);
  return s;
}

}  // namespace teleop
