// teleop-map end to end: the offline tool writes exactly what the mapping library computes,
// and a malformed line fails the run with its line number and leaves no output behind.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>
#include <sstream>

#include "support/process.hpp"
#include "teleop/mapping/hybrid.hpp"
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

TEST(EmptyInput, IsRefusedWithExitCode1ByTheMapAndTheReplayLeavingNoOutput) {
  // The rule (README, "Empty inputs"): an input with nothing to work on is refused as a bad
  // one, exit 1 and a line naming it, and nothing is written or published.
  const std::string header_only = write_csv("header_only.csv", {});
  const std::string out = temp_path("empty_out.csv");
  Process plain("teleop-map", {"--in", header_only, "--out", out});
  EXPECT_EQ(plain.wait(10s), 1) << plain.stderr_text();
  EXPECT_NE(plain.stderr_text().find(header_only + ": no glove sample to map"), std::string::npos)
      << plain.stderr_text();
  EXPECT_FALSE(std::filesystem::exists(out));

  // An MCAP session whose recorder saw no glove sample: 0 messages.
  TestDomain domain;
  const std::string mcap = temp_path("empty.mcap");
  Process recorder("teleop-record", {"--domain", domain.str(), "--out", mcap, "--format", "mcap",
                                     "--topics", "glove", "--duration", "0.2"});
  ASSERT_EQ(recorder.wait(30s), 0) << recorder.stderr_text();
  Process map("teleop-map", {"--in", mcap, "--out", out});
  EXPECT_EQ(map.wait(10s), 1) << map.stderr_text();
  EXPECT_NE(map.stderr_text().find("no glove sample to map"), std::string::npos)
      << map.stderr_text();
  EXPECT_FALSE(std::filesystem::exists(out));
  Process replay("teleop-glove", {"--domain", domain.str(), "--source", "replay", mcap});
  EXPECT_EQ(replay.wait(30s), 1) << replay.stderr_text();
  EXPECT_NE(replay.stderr_text().find("no glove sample to replay"), std::string::npos)
      << replay.stderr_text();
}

TEST(TeleopMap, NonNumericValueIsNamedWithItsColumn) {
  std::vector<std::vector<double>> none;
  std::string row = "7";
  for (int c = 0; c < 22; ++c) row += c == 9 ? ",x9" : ",100";
  const std::string in = write_csv("text.csv", none, row + "\n");
  const std::string out = temp_path("never.csv");
  Process p("teleop-map", {"--in", in, "--out", out});
  ASSERT_EQ(p.wait(10s), 1);
  EXPECT_NE(p.stderr_text().find(in + ":2: column 'v9': got 'x9', expected a number"),
            std::string::npos)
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

TEST(TeleopMap, RefusesAFifoOrADeviceAtOnce) {
  // A FIFO would block the open and a device such as /dev/zero never ends (teleop-map grew
  // until it ran out of memory): both are refused before they are opened.
  const std::string fifo = temp_path("glove.fifo");
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // The FIFO first: a build without the check blocks on it and fails here, rather than filling
  // the memory with /dev/zero.
  for (const std::string& in : {fifo, std::string("/dev/zero")}) {
    const std::string out = temp_path("never.csv");
    Process p("teleop-map", {"--in", in, "--out", out});
    ASSERT_EQ(p.wait(10s), 1) << in << ": " << p.stderr_text();
    EXPECT_NE(p.stderr_text().find(in + ": not a regular file"), std::string::npos)
        << p.stderr_text();
    EXPECT_FALSE(std::filesystem::exists(out));
  }
  std::filesystem::remove(fifo);
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(TeleopMap, ReadsACsvWithAByteOrderMarkAsTheSameCsvWithout) {
  const auto samples = random_samples(20);
  const std::string plain = write_csv("plain.csv", samples);
  const std::string bom = temp_path("bom.csv");
  std::ofstream(bom, std::ios::binary) << "\xEF\xBB\xBF" << read_all(plain);
  const std::string out_plain = temp_path("plain-out.csv");
  const std::string out_bom = temp_path("bom-out.csv");
  Process a("teleop-map", {"--in", plain, "--out", out_plain});
  Process b("teleop-map", {"--in", bom, "--out", out_bom});
  ASSERT_EQ(a.wait(10s), 0) << a.stderr_text();
  ASSERT_EQ(b.wait(10s), 0) << b.stderr_text();
  EXPECT_EQ(read_all(out_bom), read_all(out_plain));
}

TEST(TeleopMap, AWrongHeaderMessageNamesTheActualDifference) {
  // 23 columns, the first misnamed: the message names the column, not the count.
  std::string header = "stamp";
  for (int c = 0; c < 22; ++c) header += ",v" + std::to_string(c);
  const std::string in = temp_path("misnamed.csv");
  std::ofstream(in) << header << "\n";
  Process p("teleop-map", {"--in", in, "--out", temp_path("never.csv")});
  ASSERT_EQ(p.wait(10s), 1);
  EXPECT_NE(p.stderr_text().find(in + ":1: column 1 should be 'stamp_ns', got 'stamp'"),
            std::string::npos)
      << p.stderr_text();
}

TEST(TeleopMap, ReadsAPlainCsvCutMidLineUpToItsLastWholeLineAndReportsTheCut) {
  const auto samples = random_samples(10);
  const std::string whole = write_csv("whole.csv", samples);
  const std::string text = read_all(whole);
  const std::string cut = temp_path("cut.csv");
  std::ofstream(cut, std::ios::binary) << text.substr(0, text.size() - 30);  // inside line 11
  const std::string out = temp_path("cut-out.csv");
  Process p("teleop-map", {"--mapping", "joint", "--in", cut, "--out", out});
  ASSERT_EQ(p.wait(10s), 0) << p.stderr_text();
  EXPECT_NE(p.stderr_text().find(cut + ":11: the file ends inside this line"), std::string::npos)
      << p.stderr_text();
  std::ifstream file(out);
  std::size_t lines = 0;
  for (std::string line; std::getline(file, line);) ++lines;
  EXPECT_EQ(lines, 1u + 9u);  // the header and the nine whole sample lines
}

// --- --mapping fuzzy and hybrid: teleop-map runs the library's HybridMapping ------------------

/// Raw counts (default calibration) of a hand performing TIe (k = `k`), or free motion.
std::vector<double> posture(bool grasp, double k, double jitter) {
  std::vector<double> raw(22, 0.0);
  const auto set = [&](std::size_t c, double n) { raw[c] = std::round(255.0 * n * 100.0) / 100.0; };
  set(2, grasp ? 0.6 : 0.1);  // thumb roll
  set(3, 0.2);                // thumb-index abduction
  set(4, 0.1 + jitter);       // thumb medium, distal
  set(5, 0.1 + jitter);
  set(6, k);             // index proximal
  set(7, 0.1 + jitter);  // index medium, distal
  set(8, 0.1);
  set(9, 0.5);  // abductions
  set(13, 0.5);
  for (std::size_t c : {10u, 14u}) set(c, 0.95);  // middle and ring curled
  for (std::size_t c : {11u, 12u, 15u, 16u}) set(c, 0.9 - jitter);
  return raw;
}

/// A session alternating free motion and TIe grasps, with random samples mixed in.
std::vector<std::vector<double>> grasp_session(std::size_t n) {
  int seed{42};
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto noise = random_samples(n);
  std::vector<std::vector<double>> samples;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t phase = (i / 20) % 3;  // 20 samples free, 20 grasping, 20 random
    if (phase == 2) {
      samples.push_back(noise[i]);
    } else {
      samples.push_back(posture(phase == 1, u(rng), 0.1 * u(rng)));
    }
  }
  return samples;
}

std::string write_session_csv(const std::string& name,
                              const std::vector<std::vector<double>>& samples) {
  const std::string path = temp_path(name);
  std::ofstream out(path);
  out << "stamp_ns";
  for (int c = 0; c < 22; ++c) out << ",v" << c;
  out << "\n";
  for (std::size_t i = 0; i < samples.size(); ++i) {
    out << 1'000'000'000 + static_cast<long long>(i) * 10'000'000;  // 100 Hz
    for (double v : samples[i]) out << "," << v;
    out << "\n";
  }
  return path;
}

/// Runs teleop-map and checks every output line against `expected` (the library's
/// HybridMapping on the same samples and stamps). Returns the number of pose-mode lines.
std::size_t expect_map_output_equals_library(const std::vector<std::string>& args,
                                             const std::vector<std::vector<double>>& samples,
                                             mapping::HybridMapping expected) {
  const std::string in = write_session_csv("session.csv", samples);
  const std::string out = temp_path("commands.csv");
  std::vector<std::string> all = args;
  for (const std::string& a : {std::string("--in"), in, std::string("--out"), out}) {
    all.push_back(a);
  }
  Process p("teleop-map", all);
  const auto code = p.wait(10s);
  EXPECT_EQ(code, 0) << p.stderr_text();
  std::ifstream file(out);
  std::string line;
  EXPECT_TRUE(std::getline(file, line));
  std::size_t pose = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!std::getline(file, line)) {
      ADD_FAILURE() << "missing output line " << i;
      return pose;
    }
    const auto fields = split(line);
    if (fields.size() != 26u) {
      ADD_FAILURE() << "line " << i << ": " << line;
      return pose;
    }
    const auto r =
        expected.step(samples[i], 1'000'000'000 + static_cast<long long>(i) * 10'000'000);
    if (!r) {
      ADD_FAILURE() << "the library refused sample " << i;
      return pose;
    }
    EXPECT_EQ(fields[1], mapping::output_mode_name(r->mode)) << "sample " << i;
    EXPECT_EQ(std::stoi(fields[2]), mapping::gt_of(r->gt)) << "sample " << i;
    for (std::size_t a = 0; a < 9; ++a) {
      EXPECT_EQ(std::stod(fields[3 + a]), r->alpha[a]) << "sample " << i << " alpha" << a;
    }
    EXPECT_EQ(std::stod(fields[12]), r->progress) << "sample " << i;
    for (std::size_t j = 0; j < 13; ++j) {
      EXPECT_EQ(std::stod(fields[13 + j]), r->joints[j]) << "sample " << i << " joint " << j;
    }
    pose += r->mode == mapping::OutputMode::kPose ? 1 : 0;
  }
  EXPECT_FALSE(std::getline(file, line)) << "extra output: " << line;
  return pose;
}

mapping::HybridMapping library(mapping::MappingKind kind, const mapping::HybridConfig& h = {}) {
  return mapping::HybridMapping(kind, mapping::JointSpaceConfig{}, mapping::FuzzyConfig{},
                                mapping::PoseConfig{}, h);
}

TEST(TeleopMap, FuzzyMappingWritesWhatTheLibrarysHybridMappingComputes) {
  const auto samples = grasp_session(300);
  const std::size_t pose = expect_map_output_equals_library({"--mapping", "fuzzy"}, samples,
                                                            library(mapping::MappingKind::kFuzzy));
  EXPECT_EQ(pose, samples.size());  // fuzzy is pose mapping throughout
}

TEST(TeleopMap, HybridMappingWritesWhatTheLibrarysHybridMappingComputes) {
  const auto samples = grasp_session(300);
  const std::size_t pose = expect_map_output_equals_library({"--mapping", "hybrid"}, samples,
                                                            library(mapping::MappingKind::kHybrid));
  EXPECT_GT(pose, 50u);
  EXPECT_LT(pose, samples.size());
}

TEST(TeleopMap, HybridIsTheDefaultMapping) {
  const auto samples = grasp_session(120);
  expect_map_output_equals_library({}, samples, library(mapping::MappingKind::kHybrid));
}

TEST(TeleopMap, LatchedBlendedHybridFromTheConfigMatchesTheLibrary) {
  const std::string config = temp_path("latched.yaml");
  std::ofstream(config) << "hybrid:\n  mode: latched\n  tau_enter: 0.6\n  tau_exit: 0.3\n"
                           "  enter_samples: 3\n  k_release: 0.15\n  blend_s: 0.08\n"
                           "  max_joint_speed_rad_s: 4.0\n";
  mapping::HybridConfig h;
  h.mode = mapping::SwitchMode::kLatched;
  h.tau_enter = 0.6;
  h.tau_exit = 0.3;
  h.enter_samples = 3;
  h.k_release = 0.15;
  h.blend_s = 0.08;
  h.max_joint_speed_rad_s = 4.0;
  const auto samples = grasp_session(300);
  const std::size_t pose =
      expect_map_output_equals_library({"--mapping", "hybrid", "--config", config}, samples,
                                       library(mapping::MappingKind::kHybrid, h));
  EXPECT_GT(pose, 20u);
}

}  // namespace
}  // namespace teleop::testing
