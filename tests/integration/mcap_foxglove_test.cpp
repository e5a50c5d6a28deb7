// MCAP sessions read by an independent reader (docs/foxglove.md): teleop-record --format mcap
// beside a CSV recorder on one domain, then tests/mcap/read_mcap.mjs reads each file with the
// MCAP project's TypeScript reader (@mcap/core) and decodes every message with Foxglove's OMG
// IDL decoder from the schema text in the file. Every decoded value is compared with the CSV
// session's (the samples as Fast DDS delivered them to the other recorder): a clean recording
// holds all of them and is indexed; a SIGKILLed one a prefix, read by the stream reader, and
// its copy by teleop-record --reindex the same prefix through the index.
//
// Without node or tests/mcap/node_modules (deploy/setup.sh installs both) the test is skipped
// saying what is missing (GTEST_SKIP: ctest reports it SKIPPED, never passed).

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/mcap_recording.hpp"
#include "support/process.hpp"
#include "support/recorded.hpp"
#include "teleop/csv/csv.hpp"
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
  for (const char* p :
       {"@mcap/core", "@foxglove/omgidl-parser", "@foxglove/omgidl-serialization"}) {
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

/// Compares the decoded messages with the CSV session's rows, in order per topic; returns how
/// many there were. Past the CSV session's last row of a topic, at most kLastSamplesMayDiffer
/// messages may follow, each the next seq.
std::size_t compare(const json& messages, const std::vector<session::RecordedGlove>& gloves,
                    const std::vector<session::RecordedWrist>& wrists) {
  std::size_t g = 0;
  std::size_t w = 0;
  std::size_t later = 0;  // past the CSV session's end
  std::map<std::string, std::uint64_t> last_seq;
  for (const json& m : messages) {
    const json& v = m["value"];
    const json& h = v["header"];
    const session::RecordedHeader* expected = nullptr;
    if (m["topic"] == "teleop/glove") {
      EXPECT_EQ(m["schema"], "teleop::GloveSample");
      if (g >= gloves.size()) {
        EXPECT_EQ(u64(h["seq"]), last_seq["glove"] + 1);
        last_seq["glove"] = u64(h["seq"]);
        ++later;
        continue;
      }
      const session::RecordedGlove& e = gloves[g++];
      last_seq["glove"] = e.header.seq;
      expected = &e.header;
      EXPECT_EQ(v["model"].get<int>(), static_cast<int>(e.model)) << g;
      EXPECT_EQ(v["performed"].get<int>(), e.performed) << g;
      EXPECT_EQ(v["values"].get<std::vector<double>>(), e.values) << g;
    } else if (m["topic"] == "teleop/wrist") {
      EXPECT_EQ(m["schema"], "teleop::WristPose");
      if (w >= wrists.size()) {
        EXPECT_EQ(u64(h["seq"]), last_seq["wrist"] + 1);
        last_seq["wrist"] = u64(h["seq"]);
        ++later;
        continue;
      }
      const session::RecordedWrist& e = wrists[w++];
      last_seq["wrist"] = e.header.seq;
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
  EXPECT_LE(later, 2 * kLastSamplesMayDiffer);
  return g + w + later;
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
  const std::size_t csv_total = gloves.size() + wrists.size();
  EXPECT_GE(clean["messages"].size() + 2 * kLastSamplesMayDiffer, csv_total);
  EXPECT_EQ(u64(clean["statistics"]["message_count"]), clean["messages"].size());
  EXPECT_EQ(compare(clean["messages"], gloves, wrists), clean["messages"].size());

  const json killed = read_with_node(node, r.killed);
  EXPECT_FALSE(killed["indexed"].get<bool>());  // no summary: it was never closed
  EXPECT_FALSE(killed["footer"].get<bool>());
  const std::size_t n = compare(killed["messages"], gloves, wrists);
  EXPECT_GT(n, 200U);
  EXPECT_LT(n, clean["messages"].size());

  // The killed file copied into an indexed one: the index reader reads the same messages.
  const std::string reindexed = temp_path("reindexed.mcap");
  Process copy(bin_dir() + "/teleop-record", {"--reindex", r.killed, "--out", reindexed});
  ASSERT_EQ(copy.wait(60s), 0) << copy.stderr_text();
  const json fixed = read_with_node(node, reindexed);
  EXPECT_TRUE(fixed["indexed"].get<bool>()) << fixed["indexed_error"];
  EXPECT_EQ(compare(fixed["messages"], gloves, wrists), n);
  std::printf("clean: %zu messages (indexed), killed: %zu of %zu, reindexed: %zu (indexed)\n",
              clean["messages"].size(), n, gloves.size() + wrists.size(), fixed["messages"].size());
}

/// The CSV file's rows by (source, seq): every column as its text.
std::map<std::pair<std::string, std::uint64_t>, std::map<std::string, std::string>> rows_of(
    const std::string& path) {
  std::map<std::pair<std::string, std::uint64_t>, std::map<std::string, std::string>> out;
  csv::Reader in(path);
  while (const csv::Row* row = in.next()) {
    std::map<std::string, std::string> fields;
    for (std::size_t c = 0; c < row->size(); ++c) fields[in.columns()[c]] = row->text(c);
    out[{row->text(4), row->number<std::uint64_t>(1)}] = std::move(fields);
  }
  return out;
}

double number(const std::string& text) {
  double v = 0;
  EXPECT_TRUE(csv::parse_field(text, v)) << text;
  return v;
}

/// One decoded message against its CSV row: every column the CSV file has.
void expect_row(const std::string& topic, const json& v,
                const std::map<std::string, std::string>& row) {
  const auto num = [&](const std::string& column) { return number(row.at(column)); };
  const auto expect_numbers = [&](const json& values, const char* prefix) {
    std::size_t n = 0;
    while (row.count(prefix + std::to_string(n)) != 0) ++n;
    ASSERT_EQ(values.size(), n) << topic << " " << prefix;
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(values[i].get<double>(), num(prefix + std::to_string(i)))
          << topic << " " << prefix << i;
    }
  };
  const auto expect_pose = [&](const json& pose) {
    EXPECT_EQ(pose["position"]["x"].get<double>(), num("px")) << topic;
    EXPECT_EQ(pose["position"]["y"].get<double>(), num("py")) << topic;
    EXPECT_EQ(pose["position"]["z"].get<double>(), num("pz")) << topic;
    EXPECT_EQ(pose["orientation"]["w"].get<double>(), num("qw")) << topic;
    EXPECT_EQ(pose["orientation"]["x"].get<double>(), num("qx")) << topic;
    EXPECT_EQ(pose["orientation"]["y"].get<double>(), num("qy")) << topic;
    EXPECT_EQ(pose["orientation"]["z"].get<double>(), num("qz")) << topic;
  };
  EXPECT_EQ(i64(v["header"]["stamp_ns"]), std::stoll(row.at("stamp_ns"))) << topic;
  EXPECT_EQ(i64(v["header"]["origin_stamp_ns"]), std::stoll(row.at("origin_stamp_ns"))) << topic;
  if (topic == "teleop/hand/command") {
    EXPECT_EQ(session::mapping_mode_name(static_cast<MappingMode>(v["mode"].get<int>())),
              row.at("mode"));
    EXPECT_EQ(v["grasp_type"].get<int>(), std::stoi(row.at("grasp_type")));
    EXPECT_EQ(v["progress"].get<double>(), num("progress"));
    expect_numbers(v["alpha"], "alpha");
    expect_numbers(v["joints"], "j");
  } else if (topic == "teleop/arm/command") {
    expect_pose(v["target"]);
    EXPECT_EQ(v["engaged"].get<bool>() ? "1" : "0", row.at("engaged"));
  } else if (topic == "teleop/hand/state") {
    EXPECT_EQ(session::hand_status_name(static_cast<HandStatus>(v["status"].get<int>())),
              row.at("status"));
    EXPECT_EQ(u64(v["applied_command_seq"]), std::stoull(row.at("applied_command_seq")));
    expect_numbers(v["joints"], "j");
  } else if (topic == "teleop/arm/state") {
    EXPECT_EQ(session::arm_status_name(static_cast<ArmStatus>(v["status"].get<int>())),
              row.at("status"));
    EXPECT_EQ(u64(v["applied_command_seq"]), std::stoull(row.at("applied_command_seq")));
    expect_pose(v["ee_pose"]);
    expect_numbers(v["joints"], "j");
  } else if (topic == "teleop/glove") {
    expect_numbers(v["values"], "v");
  } else if (topic == "teleop/wrist") {
    expect_pose(v["pose"]);
  }
}

TEST(McapFoxglove, EveryTopicOfAPipelineDecodesAsTheCsvSessionShowsIt) {
  std::string node;
  const std::string missing = missing_node(node);
  if (!missing.empty()) GTEST_SKIP() << missing << "; deploy/setup.sh installs it";
  TestDomain domain;
  const auto bin = [](const std::string& name) { return bin_dir() + "/" + name; };
  const std::vector<std::string> d{"--domain", domain.str()};
  const std::string csv_dir = temp_path("csv");
  const std::string file = temp_path("all.mcap");
  Process csv_recorder(bin("teleop-record"), {"--domain", domain.str(), "--out", csv_dir,
                                              "--config", fast_flush_config()});
  Process mcap_recorder(bin("teleop-record"), {"--domain", domain.str(), "--format", "mcap",
                                               "--out", file, "--config", fast_flush_config()});
  ASSERT_TRUE(
      eventually([&] { return fs::exists(csv_dir + "/manifest.yaml") && fs::exists(file); }, 10s));
  Process sim(bin("teleop-hand-sim"), d);
  Process hand(bin("teleop-hand-server"), d);
  Process arm(bin("teleop-arm-server"), d);
  Process mapper(bin("teleop-mapper"), d);
  const std::vector<std::string> publish{"--domain",       domain.str(), "--duration", "3",
                                         "--wait-readers", "3"};  // the mapper, two recorders
  Process glove(bin("teleop-glove"), publish);
  Process tracker(bin("teleop-tracker"), publish);
  EXPECT_EQ(glove.wait(60s), 0) << glove.stderr_text();
  EXPECT_EQ(tracker.wait(60s), 0) << tracker.stderr_text();
  // The operator's samples are in both recorders (but for the last few, as for every topic
  // below). Both recorders stop together, the servers still publishing: the last samples of
  // those may be in one file only, as the first may.
  const std::size_t gloves = published_samples(glove.stderr_text()).value_or(0);
  const std::size_t wrists = published_samples(tracker.stderr_text()).value_or(0);
  EXPECT_TRUE(wait_until(
      [&] {
        for (const std::string& path : {csv_dir, file}) {
          if (recorded_gloves(path) + kLastSamplesMayDiffer < gloves ||
              recorded_wrists(path) + kLastSamplesMayDiffer < wrists)
            return false;
        }
        return true;
      },
      5s, "both recorders holding the operator's samples"));
  ASSERT_EQ(kill(csv_recorder.pid(), SIGTERM), 0);
  ASSERT_EQ(kill(mcap_recorder.pid(), SIGTERM), 0);
  EXPECT_EQ(csv_recorder.wait(20s), 0) << csv_recorder.stderr_text();
  EXPECT_EQ(mcap_recorder.wait(20s), 0) << mcap_recorder.stderr_text();
  for (Process* p : {&mapper, &arm, &hand, &sim}) EXPECT_EQ(p->stop(20s), 0) << p->stderr_text();

  const json read = read_with_node(node, file);
  EXPECT_TRUE(read["indexed"].get<bool>()) << read["indexed_error"];
  std::map<std::string, std::size_t> compared;
  std::map<std::string, std::size_t> messages;
  std::map<std::string,
           std::map<std::pair<std::string, std::uint64_t>, std::map<std::string, std::string>>>
      rows;
  for (const session::TopicInfo& t : session::kTopics)
    rows[t.topic] = rows_of(csv_dir + "/" + t.file);
  for (const json& m : read["messages"]) {
    const std::string topic = m["topic"];
    ++messages[topic];
    const json& h = m["value"]["header"];
    const auto row = rows[topic].find({h["source"].get<std::string>(), u64(h["seq"])});
    // The recorders started a moment apart: the servers' first (or last) samples may be in one
    // file only. Every sample in both is compared.
    if (row == rows[topic].end()) continue;
    expect_row(topic, m["value"], row->second);
    ++compared[topic];
  }
  for (const session::TopicInfo& t : session::kTopics) {
    EXPECT_GT(compared[t.topic], 100U) << t.topic;
    EXPECT_GE(compared[t.topic] + 2 * kLastSamplesMayDiffer + 20, messages[t.topic]) << t.topic;
    std::printf("%s: %zu messages, %zu compared with the CSV session\n", t.topic, messages[t.topic],
                compared[t.topic]);
  }
}

}  // namespace
}  // namespace teleop::testing
