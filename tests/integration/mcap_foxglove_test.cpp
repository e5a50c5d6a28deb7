// MCAP sessions read by an independent reader (docs/foxglove.md): teleop-record --format mcap
// beside a CSV recorder on one domain, then tests/mcap/read_mcap.mjs reads each file with the
// MCAP project's TypeScript reader (@mcap/core) and decodes every message with Foxglove's OMG
// IDL decoder from the schema text in the file. Every decoded value is compared with the CSV
// session's (the samples as Fast DDS delivered them to the other recorder): a clean recording
// holds all of them and is indexed; a SIGKILLed one a prefix, read by the stream reader.
//
// Without node or tests/mcap/node_modules (deploy/setup.sh installs both) the test is skipped
// saying what is missing (GTEST_SKIP: ctest reports it SKIPPED, never passed).

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/mcap_recording.hpp"
#include "support/process.hpp"
#include "teleop/session/session.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using nlohmann::json;

std::string find_node() {
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string candidate = dirs.substr(start, end - start) + "/node";
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    start = end + 1;
  }
  return {};
}

/// What is missing to run the MCAP reader: "" when node and the packages are there.
std::string missing_node(std::string& node) {
  node = find_node();
  const std::string modules = source_dir() + "/tests/mcap/node_modules";
  std::string missing;
  if (node.empty()) missing = "node is not on PATH";
  for (const char* p : {"@mcap/core", "@foxglove/omgidl-parser", "@foxglove/omgidl-serialization"}) {
    if (missing.empty() && !fs::exists(modules + "/" + p + "/package.json")) {
      missing = modules + "/" + p + " is missing (cd tests/mcap && npm ci)";
    }
  }
  return missing;
}

json read_with_node(const std::string& node, const std::string& file) {
  Process p(node, {source_dir() + "/tests/mcap/read_mcap.mjs", file});
  EXPECT_EQ(p.wait(60s), 0) << p.stderr_text();
  return json::parse(p.stdout_text());
}

std::uint64_t u64(const json& v) { return std::stoull(v.get<std::string>()); }
std::int64_t i64(const json& v) { return std::stoll(v.get<std::string>()); }

/// Compares the decoded messages of `topic` with the CSV session's rows, in order; returns
/// how many there were.
std::size_t compare(const json& messages, const std::vector<session::RecordedGlove>& gloves,
                    const std::vector<session::RecordedWrist>& wrists) {
  std::size_t g = 0;
  std::size_t w = 0;
  for (const json& m : messages) {
    const json& v = m["value"];
    const json& h = v["header"];
    const session::RecordedHeader* expected = nullptr;
    if (m["topic"] == "teleop/glove") {
      EXPECT_EQ(m["schema"], "teleop::GloveSample");
      if (g >= gloves.size()) {
        ADD_FAILURE() << "more glove messages than the CSV session's " << gloves.size();
        return g + w;
      }
      const session::RecordedGlove& e = gloves[g++];
      expected = &e.header;
      EXPECT_EQ(v["model"].get<int>(), static_cast<int>(e.model)) << g;
      EXPECT_EQ(v["performed"].get<int>(), e.performed) << g;
      EXPECT_EQ(v["values"].get<std::vector<double>>(), e.values) << g;
    } else if (m["topic"] == "teleop/wrist") {
      EXPECT_EQ(m["schema"], "teleop::WristPose");
      if (w >= wrists.size()) {
        ADD_FAILURE() << "more wrist messages than the CSV session's " << wrists.size();
        return g + w;
      }
      const session::RecordedWrist& e = wrists[w++];
      expected = &e.header;
      const json& p = v["pose"]["position"];
      const json& q = v["pose"]["orientation"];
      EXPECT_EQ((std::array<double, 3>{p["x"], p["y"], p["z"]}), e.position) << w;
      EXPECT_EQ((std::array<double, 4>{q["w"], q["x"], q["y"], q["z"]}), e.orientation) << w;
      EXPECT_EQ(v["deadman"].get<bool>(), e.deadman) << w;
    } else {
      ADD_FAILURE() << "a message on " << m["topic"];
      continue;
    }
    EXPECT_EQ(u64(h["seq"]), expected->seq);
    EXPECT_EQ(i64(h["stamp_ns"]), expected->stamp_ns);
    EXPECT_EQ(i64(h["origin_stamp_ns"]), expected->origin_stamp_ns);
    EXPECT_EQ(h["source"].get<std::string>(), expected->source);
    // The MCAP times: log_time the recorder's receive time (within the CSV recorder's by a
    // scheduling delay), publish_time the sample's stamp, sequence its seq.
    EXPECT_EQ(i64(m["publish_time"]), expected->stamp_ns);
    EXPECT_EQ(m["sequence"].get<std::uint64_t>(), expected->seq & 0xFFFFFFFFU);
    EXPECT_LT(std::abs(static_cast<double>(i64(m["log_time"]) - expected->recv_ns)), 1e9);
  }
  return g + w;
}

TEST(McapFoxglove, TheMcapReaderDecodesEveryMessageAsPublishedAndAKilledFileUpToItsLastFlush) {
  std::string node;
  const std::string missing = missing_node(node);
  if (!missing.empty()) GTEST_SKIP() << missing << "; deploy/setup.sh installs it";
  TestDomain domain;
  const McapRecording r = record_csv_and_mcap(domain);
  const auto gloves = session::read_glove(r.csv_dir);
  const auto wrists = session::read_wrist(r.csv_dir);
  ASSERT_GT(gloves.size(), 300U);
  ASSERT_GT(wrists.size(), 300U);

  const json clean = read_with_node(node, r.clean + "/session.mcap");
  EXPECT_TRUE(clean["indexed"].get<bool>()) << clean["indexed_error"];
  EXPECT_TRUE(clean["footer"].get<bool>());
  EXPECT_EQ(clean["messages"].size(), gloves.size() + wrists.size());
  EXPECT_EQ(u64(clean["statistics"]["message_count"]), gloves.size() + wrists.size());
  EXPECT_EQ(compare(clean["messages"], gloves, wrists), gloves.size() + wrists.size());

  const json killed = read_with_node(node, r.killed);
  EXPECT_FALSE(killed["indexed"].get<bool>());  // no summary: it was never closed
  EXPECT_FALSE(killed["footer"].get<bool>());
  const std::size_t n = compare(killed["messages"], gloves, wrists);
  EXPECT_GT(n, 200U);
  EXPECT_LT(n, gloves.size() + wrists.size());
  std::printf("clean: %zu messages (indexed), killed: %zu of %zu\n", clean["messages"].size(), n,
              gloves.size() + wrists.size());
}

}  // namespace
}  // namespace teleop::testing
