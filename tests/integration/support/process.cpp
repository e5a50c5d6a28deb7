#include "process.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

namespace teleop::testing {

std::string bin_dir() { return TELEOP_BIN_DIR; }

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string source_dir() { return TELEOP_SOURCE_DIR; }

std::optional<std::uint64_t> published_samples(const std::string& stderr_text) {
  const std::string key = "published ";
  for (std::size_t at = stderr_text.rfind(key); at != std::string::npos;
       at = at == 0 ? std::string::npos : stderr_text.rfind(key, at - 1)) {
    std::size_t end = at + key.size();
    std::uint64_t n = 0;
    bool digits = false;
    while (end < stderr_text.size() && std::isdigit(static_cast<unsigned char>(stderr_text[end]))) {
      n = n * 10 + static_cast<std::uint64_t>(stderr_text[end++] - '0');
      digits = true;
    }
    if (digits && stderr_text.compare(end, 8, " samples") == 0) return n;
  }
  return std::nullopt;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  std::istringstream in(text);
  while (std::getline(in, line)) {
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

std::string temp_path(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string dir = ::testing::TempDir() + "teleop-" + std::to_string(getpid());
  if (info != nullptr) {
    dir += std::string("-") + info->test_suite_name() + "-" + info->name();
  }
  for (char& c : dir) {
    if (c == '/' && &c != dir.data()) continue;
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '/' &&
        c != '.') {
      c = '_';
    }
  }
  // The directory is named by this process's PID, which the kernel reuses: one left by an
  // earlier run (same PID, same test) would hand this test its stale files, such as a
  // component's stderr with the port it logged then. Emptied on this process's first use.
  static std::mutex mutex;
  static std::set<std::string> fresh;
  {
    const std::lock_guard lock(mutex);
    std::error_code ignored;  // what cannot be removed (another user's) is overwritten
    if (fresh.insert(dir).second) std::filesystem::remove_all(dir, ignored);
  }
  std::filesystem::create_directories(dir);
  return dir + "/" + name;
}

namespace {
std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

Process::Process(const std::string& executable, std::vector<std::string> args)
    : name_(executable) {
  static int counter = 0;
  const std::string base = temp_path(std::filesystem::path(executable).filename().string() + "-" +
                                    std::to_string(counter++));
  out_path_ = base + ".out";
  err_path_ = base + ".err";
  const std::string path = executable.find('/') == std::string::npos
                               ? bin_dir() + "/" + executable
                               : executable;
  args.insert(args.begin(), path);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  // Created (emptied) here, not in the child: a read right after the fork sees an empty
  // file, never what an earlier process of the same name left.
  const int out = open(out_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int err = open(err_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (out < 0 || err < 0) {
    if (out >= 0) close(out);
    if (err >= 0) close(err);
    throw std::runtime_error("cannot create " + base + ".out/.err");
  }
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ == 0) {
    // A test process that dies (an abort, a sanitizer's halt_on_error) takes its children
    // with it: SIGTERM, which every component and script handles as a clean stop; otherwise
    // they ran on, holding the test's domain and ports. (Processes are started from the
    // test's main thread, whose end is what this signal follows.)
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);  // the test died before the line above
    dup2(out, STDOUT_FILENO);
    dup2(err, STDERR_FILENO);
    // dup2 onto itself (a test run with stdout or stderr closed) keeps close-on-exec.
    if (out == STDOUT_FILENO) fcntl(out, F_SETFD, 0);
    if (err == STDERR_FILENO) fcntl(err, F_SETFD, 0);
    execv(path.c_str(), argv.data());
    _exit(127);
  }
  close(out);
  close(err);
  if (pid_ < 0) throw std::runtime_error("fork failed");
}

Process::~Process() {
  if (running()) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
}

bool Process::running() {
  if (exit_code_) return false;
  int status = 0;
  const pid_t r = waitpid(pid_, &status, WNOHANG);
  if (r == 0) return true;
  exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return false;
}

std::optional<int> Process::wait(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (running()) {
    if (std::chrono::steady_clock::now() >= end) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));  // the poll of a wait with a deadline
  }
  return exit_code_;
}

std::optional<int> Process::stop(std::chrono::milliseconds timeout, int signal) {
  if (running()) kill(pid_, signal);
  const auto code = wait(timeout);
  if (!code) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    exit_code_ = 128 + SIGKILL;
  }
  return code;
}

std::string Process::stderr_text() const { return read_file(err_path_); }
std::string Process::stdout_text() const { return read_file(out_path_); }

TestDomain::TestDomain() {
  const std::string dir = "/tmp/teleop-dds-test-domains";
  mkdir(dir.c_str(), 0777);
  // Domains 1..100 belong to the tests; each is held by an flock for a test's lifetime. Their
  // Fast DDS ports (7400 + 250 * domain + ...) all lie below Linux's ephemeral range (32768 up):
  // in it, a port another process took for an outgoing socket could keep a participant from
  // binding its discovery port, and the pair would never match.
  for (int d = 1 + static_cast<int>(getpid() % 100), n = 0; n < 100; ++n, ++d) {
    const int id = 1 + (d - 1) % 100;
    const std::string path = dir + "/" + std::to_string(id) + ".lock";
    const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (flock(fd, LOCK_EX | LOCK_NB) == 0) {
      id_ = id;
      lock_fd_ = fd;
      return;
    }
    close(fd);
  }
  throw std::runtime_error("no free DDS test domain in 1..100");
}

TestDomain::~TestDomain() {
  if (lock_fd_ >= 0) close(lock_fd_);  // releases the flock
}

}  // namespace teleop::testing
