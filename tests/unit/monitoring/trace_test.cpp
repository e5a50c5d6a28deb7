// teleop-monitor --trace (teleop::monitoring::TraceWriter): rows of the live state into
// FILE.partial, put in place as FILE by the atomic replace; a writer killed meanwhile never
// leaves a half-written FILE. Real files, a real child process killed with SIGKILL.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "teleop/core/error.hpp"
#include "teleop/core/time.hpp"
#include "teleop/monitoring/trace.hpp"

namespace teleop::monitoring {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string l; std::getline(s, l);) out.push_back(l);
  return out;
}

std::size_t fields(const std::string& line) {
  return static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
}

/// A live state with a 3-joint hand command, a hand state and an arm state.
void fill(LiveState& live) {
  HandCommand c;
  c.joints({0.1, 0.2, 0.3});
  live.on_hand_command(c);
  HandState s;
  s.joints({0.11, 0.21, 0.31});
  live.on_hand_state(s);
  ArmState a;
  a.header().stamp_ns(1);
  a.target().position().x(0.5);
  a.ee_pose().position().x(0.49);
  live.on_arm_state(a);
}

/// Waits (up to 30 s) until `done` holds; false if it never did.
template <typename F>
bool wait_until(F done) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

class Trace : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("teleop_trace_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

constexpr std::size_t kColumns = 1 + 3 + 3 + 6;  // t_s, commanded, measured, arm target + ee

TEST_F(Trace, WritesTheHeaderThenWholeRowsAndPutsTheFileInPlace) {
  const std::string path = (dir_ / "trace.csv").string();
  LiveState live;
  fill(live);
  TraceWriter trace(path, live, monotonic_ns(), {.period = std::chrono::milliseconds(2)});
  ASSERT_TRUE(wait_until([&] { return trace.rows() >= 5; }));
  EXPECT_FALSE(fs::exists(path));  // only FILE.partial while it runs
  EXPECT_TRUE(fs::exists(path + ".partial"));
  trace.finish();
  EXPECT_FALSE(fs::exists(path + ".partial"));
  const auto lines = lines_of(read(path));
  ASSERT_GE(lines.size(), 6u);
  EXPECT_EQ(lines[0],
            "t_s,commanded_0,commanded_1,commanded_2,measured_0,measured_1,measured_2,"
            "arm_target_x,arm_target_y,arm_target_z,arm_ee_x,arm_ee_y,arm_ee_z");
  EXPECT_EQ(lines.size(), 1 + trace.rows());
  for (std::size_t i = 1; i < lines.size(); ++i) {
    EXPECT_EQ(fields(lines[i]), kColumns) << lines[i];
    EXPECT_NE(lines[i].find(",0.1,0.2,0.3,0.11,0.21,0.31,0.5,0,0,0.49,0,0"), std::string::npos)
        << lines[i];
  }
}

TEST_F(Trace, StaysEmptyBeforeAHandCommandCame) {
  const std::string path = (dir_ / "trace.csv").string();
  LiveState live;
  TraceWriter trace(path, live, monotonic_ns(), {.period = std::chrono::milliseconds(1)});
  trace.finish();
  EXPECT_EQ(read(path), "");
  EXPECT_EQ(trace.rows(), 0u);
}

TEST_F(Trace, KilledMidRunLeavesTheOldFileWholeAndTheRowsInThePartialOne) {
  const std::string path = (dir_ / "trace.csv").string();
  {
    std::ofstream old(path);
    old << "t_s,commanded_0\n1,2\n";
  }
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // writes rows until killed; never returns into the test runner
    try {
      LiveState live;
      fill(live);
      TraceWriter trace(path, live, monotonic_ns(), {.period = std::chrono::milliseconds(1)});
      for (;;) ::pause();
    } catch (...) {
    }
    ::_exit(1);
  }
  const bool rows = wait_until([&] { return lines_of(read(path + ".partial")).size() >= 20; });
  ::kill(child, SIGKILL);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(rows) << "the child wrote no rows";
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(read(path), "t_s,commanded_0\n1,2\n");  // never replaced by a half-written one
  const auto partial = lines_of(read(path + ".partial"));
  EXPECT_EQ(fields(partial.at(0)), kColumns);
  EXPECT_EQ(fields(partial.at(1)), kColumns);
}

TEST_F(Trace, RefusesAFileItCannotOpenNamingIt) {
  const std::string path = (dir_ / "no-such-folder" / "trace.csv").string();
  try {
    TraceWriter::check_writable(path);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ".partial"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cannot open it for writing (--trace)"), std::string::npos);
  }
  LiveState live;
  EXPECT_THROW(TraceWriter(path, live, monotonic_ns()), ConfigError);
}

}  // namespace
}  // namespace teleop::monitoring
