#include "teleop/monitoring/trace.hpp"

#include <utility>

#include "teleop/core/error.hpp"
#include "teleop/core/file.hpp"
#include "teleop/core/log.hpp"
#include "teleop/core/time.hpp"

namespace teleop::monitoring {

TraceWriter::TraceWriter(std::string path, const LiveState& live, std::int64_t start_mono_ns,
                         TraceOptions options)
    : path_(std::move(path)),
      partial_(path_ + ".partial"),
      live_(live),
      start_mono_ns_(start_mono_ns),
      options_(options) {
  out_.open(partial_, std::ios::trunc);
  if (!out_) throw ConfigError(partial_, "cannot open it for writing (--trace)");
  thread_ = std::thread([this] { loop(); });
}

TraceWriter::~TraceWriter() { stop(); }

void TraceWriter::check_writable(const std::string& path) {
  if (!std::ofstream(path + ".partial", std::ios::trunc)) {
    throw ConfigError(path + ".partial", "cannot open it for writing (--trace)");
  }
}

void TraceWriter::finish() {
  stop();
  out_.close();
  if (!out_) throw Error("--trace: writing " + partial_ + " failed");
  replace_file_atomic(partial_, path_);
  log::info("trace: ", rows(), " rows in ", path_);
}

std::uint64_t TraceWriter::rows() const {
  const std::lock_guard lock(mutex_);
  return rows_ > options_.max_rows ? options_.max_rows : rows_;
}

void TraceWriter::stop() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void TraceWriter::loop() {
  std::unique_lock lock(mutex_);
  auto next = std::chrono::steady_clock::now();
  std::size_t joints = 0;
  while (!stopping_) {
    next += options_.period;
    if (wake_.wait_until(lock, next, [this] { return stopping_; })) break;
    if (joints == 0) {
      const auto header = live_.trace_header();
      if (!header) continue;
      joints = header->second;
      out_ << header->first << '\n';
    }
    if (rows_ >= options_.max_rows) {
      if (rows_++ == options_.max_rows) {
        log::warn("trace: ", options_.max_rows, " rows (an hour): no more written");
      }
      continue;
    }
    const double t_s = static_cast<double>(monotonic_ns() - start_mono_ns_) * 1e-9;
    if (const auto row = live_.trace_row(t_s, joints)) {
      out_ << *row << '\n';
      ++rows_;
    }
  }
  out_.flush();
}

}  // namespace teleop::monitoring
