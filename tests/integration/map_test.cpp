// teleop-map end to end: the offline tool writes exactly what the mapping library computes,
// and a malformed line fails the run with its line number and leaves no output behind.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "support/process.hpp"
#include "teleop/mapping/joint_space.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

std::vector<std::vector<double>> random_samples(std::size_t n) {
  int seed{42};
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::uniform_real_distribution<double> counts(0.0, 255.0);
  std::vector<std::vector<double>> samples(n, std::vector<double>(22));
  for (auto& s : samples) {
    for (double& v : s) v = std::round(counts(rng) * 100.0) / 100.0;
  }
  return samples;
}

std::string write_csv(const std::string& name, const std::vector<std::vector<double>>& samples,
                      const std::string& extra_line = "") {
  const std::string path = temp_path(name);
  std::ofstream out(path);
  out << "stamp_ns";
  for (int c = 0; c < 22; ++c) out << ",v" << c;
  out << "\n";
  for (std::size_t i = 0; i < samples.size(); ++i) {
    out << 1000 + i;
    for (double v : samples[i]) out << "," << v;
    out << "\n";
  }
  out << extra_line;
  return path;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream s(line);
  std::string f;
  while (std::getline(s, f, ',')) fields.push_back(f);
  return fields;
}

TEST(TeleopMap, WritesWhatTheMappingLibraryComputes) {
  const auto samples = random_samples(50);
  const std::string in = write_csv("glove.csv", samples);
  const std::string out = temp_path("commands.csv");
  Process p("teleop-map", {"--mapping", "joint", "--in", in, "--out", out});
  ASSERT_EQ(p.wait(10s), 0) << p.stderr_text();

  std::ifstream file(out);
  std::string line;
  ASSERT_TRUE(std::getline(file, line));
  const auto header = split(line);
  ASSERT_EQ(header.size(), 1u + 2u + 9u + 1u + 13u);
  EXPECT_EQ(header[0], "stamp_ns");
  EXPECT_EQ(header[1], "mode");
  EXPECT_EQ(header[13], "j0");
  const mapping::JointSpaceConfig config;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    ASSERT_TRUE(std::getline(file, line)) << "missing output line " << i;
    const auto fields = split(line);
    ASSERT_EQ(fields.size(), header.size());
    EXPECT_EQ(std::stoll(fields[0]), static_cast<long long>(1000 + i));
    EXPECT_EQ(fields[1], "joint");
    const auto expected = mapping::joint_space_mapping(samples[i], config);
    ASSERT_TRUE(expected.has_value());
    for (std::size_t j = 0; j < 13; ++j) {
      // Shortest round-trip formatting: the value read back is the value computed.
      EXPECT_EQ(std::stod(fields[13 + j]), (*expected)[j]) << "sample " << i << " joint " << j;
    }
  }
  EXPECT_FALSE(std::getline(file, line)) << "extra output: " << line;
}

TEST(TeleopMap, MalformedLineFailsWithLineNumberAndLeavesNoOutput) {
  const auto samples = random_samples(3);
  // Line 1 is the header, lines 2-4 the samples, line 5 the broken one.
  const std::string in = write_csv("broken.csv", samples, "1003,12,abc\n");
  const std::string out = temp_path("never.csv");
  Process p("teleop-map", {"--in", in, "--out", out});
  const auto code = p.wait(10s);
  ASSERT_TRUE(code.has_value());
  EXPECT_NE(*code, 0);
  EXPECT_NE(p.stderr_text().find(in + ":5:"), std::string::npos) << p.stderr_text();
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(out + ".tmp"));
}

TEST(TeleopMap, NonNumericValueIsNamedWithItsColumn) {
  std::vector<std::vector<double>> none;
  std::string row = "7";
  for (int c = 0; c < 22; ++c) row += c == 9 ? ",x9" : ",100";
  const std::string in = write_csv("text.csv", none, row + "\n");
  const std::string out = temp_path("never.csv");
  Process p("teleop-map", {"--in", in, "--out", out});
  ASSERT_EQ(p.wait(10s), 1);
  EXPECT_NE(p.stderr_text().find(":2: v9 is not a number: 'x9'"), std::string::npos)
      << p.stderr_text();
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(TeleopMap, WrongHeaderIsRefused) {
  const std::string in = temp_path("header.csv");
  std::ofstream(in) << "time,a,b\n1,2,3\n";
  const std::string out = temp_path("never.csv");
  Process p("teleop-map", {"--in", in, "--out", out});
  ASSERT_EQ(p.wait(10s), 1);
  EXPECT_NE(p.stderr_text().find(in + ":1:"), std::string::npos) << p.stderr_text();
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace teleop::testing
