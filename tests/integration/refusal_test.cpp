// Bad input refused at start by the real executables, with exit code 2 and one line naming
// what was wrong: a non-finite number for any floating-point option of any executable (the
// options are read from each one's --help), a YAML file of nested aliases, a QoS file without
// the project's profiles, a CAN device named but absent. And SIGTERM answered at once during
// a slow start.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/process.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = temp_path(name);
  std::ofstream(path) << text;
  return path;
}

/// The options --help lists with a FLOAT value ("  --rate FLOAT:FLOAT in [1 - 5000]  ...").
std::vector<std::string> float_options(const std::string& executable) {
  Process help(executable, {"--help"});
  const auto code = help.wait(10s);
  EXPECT_EQ(code, 0) << help.stderr_text();
  std::vector<std::string> options;
  for (const std::string& line : lines_of(help.stdout_text())) {
    std::istringstream words(line);
    std::string names, type;
    words >> names >> type;
    if (names.rfind("-", 0) != 0 || type.rfind("FLOAT", 0) != 0) continue;
    options.push_back(names.substr(names.find_last_of(',') + 1));  // "-r,--rate" -> "--rate"
  }
  return options;
}

/// Runs `executable` with `args`; expects exit 2 within 10 s and exactly one stderr line,
/// which contains every one of `needles`.
void expect_refused(const std::string& executable, const std::vector<std::string>& args,
                    const std::vector<std::string>& needles) {
  Process p(executable, args);
  const auto code = p.wait(10s);
  ASSERT_TRUE(code.has_value()) << executable << " still running with a bad input";
  EXPECT_EQ(*code, 2) << p.stderr_text();
  const auto lines = lines_of(p.stderr_text());
  ASSERT_EQ(lines.size(), 1u) << p.stderr_text();
  for (const auto& needle : needles) {
    EXPECT_NE(lines[0].find(needle), std::string::npos)
        << "'" << needle << "' not in: " << lines[0];
  }
}

struct Executable {
  const char* name;
  bool has_float_options;  // so that a --help this test cannot read is noticed
};
void PrintTo(const Executable& e, std::ostream* os) { *os << e.name; }

class EveryFloatOption : public ::testing::TestWithParam<Executable> {};

TEST_P(EveryFloatOption, RefusesNanAndTheInfinitiesNamingTheOptionAndTheValue) {
  const std::vector<std::string> options = float_options(GetParam().name);
  if (!GetParam().has_float_options) {
    EXPECT_TRUE(options.empty()) << "new floating-point options: update this table";
    GTEST_SKIP() << GetParam().name << " has no floating-point option";
  }
  ASSERT_FALSE(options.empty()) << "no FLOAT option read from " << GetParam().name << " --help";
  TestDomain domain;
  for (const std::string& option : options) {
    for (const std::string value : {"nan", "inf", "-inf", "1e999"}) {
      SCOPED_TRACE(option + " " + value);
      expect_refused(GetParam().name, {"--domain", domain.str(), option, value},
                     {option, "got " + value, "expected a finite number"});
    }
  }
}

const Executable kExecutables[] = {
    {"teleop-glove", true},        {"teleop-tracker", true},  {"teleop-mapper", false},
    {"teleop-hand-server", false}, {"teleop-hand-sim", true}, {"teleop-arm-server", false},
    {"teleop-map", false},         {"teleop-monitor", true},  {"teleop-record", true},
    {"teleop-calibrate", true},    {"teleop-train", false},   {"teleop-eval", false},
    {"teleop-waypoints", true},    {"teleop-collect", true},  {"teleop-dynamixel-sim", false},
    {"teleop-ros2-control-sim", true}, {"teleop-xr", true},
    // Its floating-point options are its subcommands' (simulate --hand-length, ...).
    {"teleop-dataset", false},
};

TEST(EveryExecutable, IsInTheTableOfFloatOptions) {
  std::set<std::string> listed;
  for (const Executable& e : kExecutables) listed.insert(e.name);
  std::size_t seen = 0;
  for (const auto& entry : std::filesystem::directory_iterator(bin_dir())) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("teleop-", 0) != 0) continue;
    ++seen;
    EXPECT_TRUE(listed.count(name) == 1) << name << " is not in kExecutables: add it";
  }
  EXPECT_EQ(seen, listed.size());
}

INSTANTIATE_TEST_SUITE_P(Executables, EveryFloatOption, ::testing::ValuesIn(kExecutables),
                         [](const auto& param_info) {
                           std::string n = param_info.param.name;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

TEST(NestedAliases, AreRefusedAtOnceNamingTheFile) {
  // 359 bytes that expand to 9^9 nodes when a tree walk follows the aliases.
  std::string text = "a0: &a0 [\"lol\"]\n";
  for (int i = 1; i <= 9; ++i) {
    text += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int j = 0; j < 9; ++j) text += (j ? ", *a" : "*a") + std::to_string(i - 1);
    text += "]\n";
  }
  const std::string path = write_file("laughs.yaml", text);
  TestDomain domain;
  for (const char* executable : {"teleop-glove", "teleop-hand-server", "teleop-mapper"}) {
    SCOPED_TRACE(executable);
    expect_refused(executable, {"--domain", domain.str(), "--config", path},
                   {path, "line 1", "anchors and aliases are not accepted"});
  }
}

TEST(QosFile, WithoutTheProjectsProfilesIsRefusedNamingThem) {
  const std::string path = write_file("foreign.xml", R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <data_writer profile_name="someone_elses_writer">
      <qos><reliability><kind>BEST_EFFORT</kind></reliability></qos>
    </data_writer>
  </profiles>
</dds>
)");
  TestDomain domain;
  for (const char* executable : {"teleop-hand-server", "teleop-arm-server", "teleop-glove"}) {
    SCOPED_TRACE(executable);
    Process p(executable, {"--domain", domain.str(), "--qos", path});
    const auto code = p.wait(15s);
    ASSERT_TRUE(code.has_value()) << "still running on a foreign QoS file";
    EXPECT_EQ(*code, 2) << p.stderr_text();
    std::vector<std::string> errors;
    for (const auto& line : lines_of(p.stderr_text())) {
      if (line.find("error") != std::string::npos) errors.push_back(line);
    }
    ASSERT_EQ(errors.size(), 1u) << p.stderr_text();
    for (const std::string& needle : std::vector<std::string>{
             path, "no participant profile teleop_participant",
             "no deadline on the data_reader QoS of teleop/hand/command", "teleop/arm/command"}) {
      EXPECT_NE(errors[0].find(needle), std::string::npos)
          << "'" << needle << "' not in " << errors[0];
    }
  }
}

TEST(CanDevice, NamedAndAbsentIsRefusedInsteadOfTheUdpFallback) {
  const std::string path = write_file("can.yaml", "can:\n  device: teleopnone0\n");
  TestDomain domain;
  for (const char* executable : {"teleop-hand-server", "teleop-hand-sim"}) {
    SCOPED_TRACE(executable);
    expect_refused(executable, {"--domain", domain.str(), "--config", path},
                   {path, "can.device", "'teleopnone0', which does not exist"});
  }
}

TEST(SlowStart, SigtermDuringTrainingEndsTheProcessAtOnceWritingNothing) {
  const std::string out = temp_path("models");
  Process p("teleop-train", {"--out-dir", out, "--models", "direct"});  // minutes of training
  // Under way: 0.5 s of its own CPU time spent (it logs nothing before training starts).
  const auto cpu_s = [&] {
    std::ifstream stat("/proc/" + std::to_string(p.pid()) + "/stat");
    std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    const std::size_t close = text.rfind(')');
    if (close == std::string::npos) return 0.0;
    std::istringstream in(text.substr(close + 2));
    std::string field;
    for (int i = 3; i <= 13; ++i) in >> field;  // state .. cmajflt
    double utime = 0, stime = 0;
    in >> utime >> stime;
    return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
  };
  ASSERT_TRUE(wait_until([&] { return cpu_s() >= 0.5 || !p.running(); }, 10s,
                         "teleop-train spending 0.5 s of CPU time"));
  ASSERT_TRUE(p.running()) << "teleop-train finished too soon for this test: " << p.stderr_text();
  const auto code = p.stop(2s, SIGTERM);  // generous: the handler exits at once
  ASSERT_TRUE(code.has_value()) << "teleop-train did not answer SIGTERM within 2 s";
  EXPECT_EQ(*code, 1) << p.stderr_text();  // an offline tool: its output was not written
  EXPECT_NE(p.stderr_text().find("stopped by a signal"), std::string::npos) << p.stderr_text();
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(out, ec)) {
    ADD_FAILURE() << "left behind: " << entry.path();
  }
}

}  // namespace
}  // namespace teleop::testing
