#pragma once
// Test support: real executables as child processes, and a DDS domain of the test's own.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "wait.hpp"

namespace teleop::testing {

/// Where the executables and the source tree are (set by CMake).
std::string bin_dir();
std::string source_dir();
/// A path for a file of this test, under a fresh per-test directory.
std::string temp_path(const std::string& name);
/// The whole file at `path` (empty when it cannot be read).
std::string slurp(const std::string& path);
/// The non-empty lines of `text` (a process's stderr, say), without their line breaks.
std::vector<std::string> lines_of(const std::string& text);

/// The count N of a publisher's exit line "published N samples" in `stderr_text` (teleop-glove,
/// -tracker), or nullopt when there is none.
std::optional<std::uint64_t> published_samples(const std::string& stderr_text);

/// A child process whose stdout and stderr go to files. Killed (SIGKILL) when destroyed
/// if still running.
class Process {
 public:
  Process(const std::string& executable, std::vector<std::string> args);
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  bool running();
  /// Sends `signal` and waits up to `timeout` for the exit; the exit code, or nullopt on
  /// timeout (the process is then killed). A death by signal gives 128 + signal.
  std::optional<int> stop(std::chrono::milliseconds timeout, int signal = SIGTERM);
  /// Waits up to `timeout` for the process to exit by itself.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  std::string stderr_text() const;
  std::string stdout_text() const;
  const std::string& name() const { return name_; }
  pid_t pid() const { return pid_; }

 private:
  std::string name_;
  std::string out_path_, err_path_;
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
};

/// A DDS domain no other test of this machine is using, held (by a lock file) for the
/// lifetime of this object. CAN ports derive from the domain, so they are unique too.
class TestDomain {
 public:
  TestDomain();
  ~TestDomain();
  TestDomain(const TestDomain&) = delete;
  TestDomain& operator=(const TestDomain&) = delete;
  int id() const { return id_; }
  std::string str() const { return std::to_string(id_); }

 private:
  int id_ = -1;
  int lock_fd_ = -1;
};

}  // namespace teleop::testing
