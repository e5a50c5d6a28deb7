// Every executable: exits 0 on SIGTERM within 2 s; refuses bad configuration with exit
// code 2 and exactly one line on stderr naming the file and the key.

#include <gtest/gtest.h>

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <fstream>
#include <thread>

#include "support/process.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

struct Component {
  const char* executable;
  const char* typed_key;  // a numeric key of its config, for the wrong-type case
  std::vector<std::string> extra_args;  // arguments it needs besides the common ones
  const char* ready = "";  // a line it logs once its participant is up and its loop starts
};

void PrintTo(const Component& c, std::ostream* os) { *os << c.executable; }

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = temp_path(name);
  std::ofstream(path) << text;
  return path;
}

/// Nested keys are written as YAML paths: "joint_space.mu_deg" -> "joint_space:\n  mu_deg: v".
std::string yaml_for(const std::string& key, const std::string& value) {
  const auto dot = key.find('.');
  if (dot == std::string::npos) return key + ": " + value + "\n";
  return key.substr(0, dot) + ":\n  " + key.substr(dot + 1) + ": " + value + "\n";
}

class LongRunning : public ::testing::TestWithParam<Component> {};

/// Waits until `p` logged its line of being up (GetParam().ready).
::testing::AssertionResult up(Process& p, const Component& c) {
  return wait_until(
      [&] { return p.stderr_text().find(c.ready) != std::string::npos || !p.running(); }, 10s,
      std::string(c.executable) + " logged \"" + c.ready + "\"");
}

TEST_P(LongRunning, ExitsZeroOnSigtermWithinTwoSeconds) {
  TestDomain domain;
  Process p(GetParam().executable, {"--domain", domain.str()});
  ASSERT_TRUE(up(p, GetParam())) << p.stderr_text();
  ASSERT_TRUE(p.running()) << "exited early: " << p.stderr_text();
  EXPECT_EQ(p.stop(2s, SIGTERM), 0) << p.stderr_text();
}

TEST_P(LongRunning, ExitsZeroOnSigintWithinTwoSeconds) {
  TestDomain domain;
  Process p(GetParam().executable, {"--domain", domain.str()});
  ASSERT_TRUE(up(p, GetParam())) << p.stderr_text();
  EXPECT_EQ(p.stop(2s, SIGINT), 0) << p.stderr_text();
}

class BadConfig : public ::testing::TestWithParam<Component> {
 protected:
  /// Runs the executable with `--config path`; expects exit 2 and one stderr line that
  /// contains every one of `needles`.
  void expect_refused(const std::string& config_path, const std::vector<std::string>& needles) {
    TestDomain domain;
    std::vector<std::string> args{"--domain", domain.str(), "--config", config_path};
    args.insert(args.end(), GetParam().extra_args.begin(), GetParam().extra_args.end());
    Process p(GetParam().executable, args);
    const auto code = p.wait(10s);
    ASSERT_TRUE(code.has_value()) << "still running with a bad config";
    EXPECT_EQ(*code, 2);
    const auto lines = lines_of(p.stderr_text());
    ASSERT_EQ(lines.size(), 1u) << p.stderr_text();
    for (const auto& needle : needles) {
      EXPECT_NE(lines[0].find(needle), std::string::npos)
          << "'" << needle << "' not in: " << lines[0];
    }
  }
};

TEST_P(BadConfig, MissingFileIsNamed) {
  const std::string path = temp_path("does-not-exist.yaml");
  expect_refused(path, {path, "cannot open"});
}

TEST_P(BadConfig, BrokenYamlNamesFileAndLine) {
  const std::string path = write_file("broken.yaml", "# comment\nrate: [1, 2\n");
  expect_refused(path, {path, "line"});
}

TEST_P(BadConfig, UnknownKeyIsNamed) {
  const std::string path = write_file("unknown.yaml", "no_such_setting: 1\n");
  expect_refused(path, {path, "no_such_setting", "unknown key"});
}

/// The components that have configuration keys.
class BadTypedConfig : public BadConfig {};

TEST_P(BadTypedConfig, WrongTypeNamesKeyAndValue) {
  const std::string key = GetParam().typed_key;
  const std::string path = write_file("wrong-type.yaml", yaml_for(key, "fast"));
  expect_refused(path, {path, key, "'fast'", "expected"});
}

const Component kLongRunning[] = {
    {"teleop-glove", "rate_hz", {}, "publishing teleop/glove"},
    {"teleop-tracker", "rate_hz", {}, "publishing teleop/wrist"},
    {"teleop-mapper", "joint_space.mu_deg", {}, "mapping teleop/glove"},
    {"teleop-hand-server", "command_timeout_ms", {}, "driving the"},
    {"teleop-hand-sim", "max_speed_rad_s", {}, "SIMULATED hand"},
    {"teleop-arm-server", "rate_hz", {}, "kinematic arm"},
    // Last, so that BadTypedConfig can leave it out: no keys of its own, only an empty file.
    // (It logs nothing more once its participant is up.)
    {"teleop-monitor", "", {}, "security: off"},
};

const auto kName = [](const auto& param_info) {
  std::string n = param_info.param.executable;
  for (char& c : n) {
    if (c == '-') c = '_';
  }
  return n;
};

INSTANTIATE_TEST_SUITE_P(Components, LongRunning, ::testing::ValuesIn(kLongRunning), kName);
INSTANTIATE_TEST_SUITE_P(Components, BadConfig, ::testing::ValuesIn(kLongRunning), kName);
// Refused before they touch any file: their configuration is read first.
const Component kOffline[] = {
    {"teleop-map", "joint_space.mu_deg", {"--in", "in.csv", "--out", "out.csv"}},
    {"teleop-record", "flush_interval_s", {"--out", "never-created-session"}},
    {"teleop-calibrate", "joint_space.mu_deg", {"--user", "x", "--from", "no-session"}},
};
INSTANTIATE_TEST_SUITE_P(Offline, BadConfig, ::testing::ValuesIn(kOffline), kName);
INSTANTIATE_TEST_SUITE_P(Components, BadTypedConfig,
                         ::testing::ValuesIn(std::begin(kLongRunning), std::end(kLongRunning) - 1),
                         kName);
INSTANTIATE_TEST_SUITE_P(Offline, BadTypedConfig, ::testing::ValuesIn(kOffline), kName);

// A socket Fast DDS cannot share on the domain's discovery port (7400 + 250 x domain): the
// component warns, naming the port, instead of discovering nobody in silence.
TEST(DiscoveryPort, HeldBySomeoneElseIsNamedInAWarning) {
  TestDomain domain;
  const int port = 7400 + 250 * domain.id();
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a), 0) << "port " << port;
  Process glove("teleop-glove", {"--domain", domain.str(), "--duration", "0.5"});
  const auto code = glove.wait(20s);
  ::close(fd);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0) << glove.stderr_text();
  EXPECT_NE(glove.stderr_text().find("UDP port " + std::to_string(port) +
                                     ", its multicast discovery port, is held by a socket"),
            std::string::npos)
      << glove.stderr_text();
  // Beside Fast DDS's own listeners on the same port, no warning.
  Process other("teleop-glove", {"--domain", domain.str(), "--duration", "3"});
  ASSERT_TRUE(wait_until(
      [&] { return other.stderr_text().find("publishing teleop/glove") != std::string::npos; }, 10s,
      "the first glove's participant up (its listeners on the port)"))
      << other.stderr_text();
  Process second("teleop-glove", {"--domain", domain.str(), "--duration", "0.5"});
  EXPECT_EQ(second.wait(20s), 0) << second.stderr_text();
  EXPECT_EQ(second.stderr_text().find("is held by a socket"), std::string::npos)
      << second.stderr_text();
  EXPECT_EQ(other.wait(20s), 0) << other.stderr_text();
}

}  // namespace
}  // namespace teleop::testing
