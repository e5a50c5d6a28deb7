#include "teleop/core/log.hpp"

#include <cstdio>
#include <mutex>

namespace teleop::log {
namespace {
std::mutex g_mutex;
std::string g_tag = "teleop";
Level g_min = Level::kInfo;

const char* name(Level level) {
  switch (level) {
    case Level::kDebug: return "debug";
    case Level::kInfo: return "info";
    case Level::kWarn: return "warning";
    case Level::kError: return "error";
  }
  return "?";
}
}  // namespace

void configure(std::string_view tag, Level min_level) {
  const std::lock_guard lock(g_mutex);
  g_tag = tag;
  g_min = min_level;
}

void write(Level level, const std::string& message) {
  const std::lock_guard lock(g_mutex);
  if (level < g_min) return;
  std::fprintf(stderr, "[%s] %s: %s\n", g_tag.c_str(), name(level), message.c_str());
  std::fflush(stderr);
}

}  // namespace teleop::log
