// What the glove and wrist sources publish is checked first (teleop/gloves/glove_model.hpp,
// teleop/wrist/wrist_check.hpp): a recorded session holding values no glove model can hold, or
// wrist samples no wrist can be at, is replayed without them (each dropped and counted) and
// refused by teleop-record --inspect, and a flood of glove datagrams reaches teleop/glove at
// the configured rate, the latest winning. Real processes, real files, a real DDS reader; the
// flood is real UDP on loopback.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include "support/process.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/gloves/udp_glove.hpp"
#include "teleop/session/mcap_session.hpp"
#include "teleop/session/session.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

std::string bin(const std::string& name) { return bin_dir() + "/" + name; }

struct GloveLog {
  explicit GloveLog(int domain)
      : participant({domain, "", "glove-sources-test"}),
        reader(participant, dds::kGlove, [this](const GloveSample& s, const dds::SampleMeta&) {
          const std::lock_guard lock(mutex);
          samples.push_back(s);
          recv_ns.push_back(monotonic_ns());
        }) {}
  std::size_t count() {
    const std::lock_guard lock(mutex);
    return samples.size();
  }
  std::mutex mutex;
  std::vector<GloveSample> samples;
  std::vector<std::int64_t> recv_ns;
  dds::Participant participant;
  dds::Reader<GloveSamplePubSubType> reader;
};

/// The values the outside tester replayed, each in one sample among good ones.
const std::vector<double>& bad_values() {
  static const std::vector<double> v{std::numeric_limits<double>::quiet_NaN(),
                                     std::numeric_limits<double>::infinity(), 1e9, -5.0, 300.0};
  return v;
}

/// 40 raw CyberGlove samples 10 ms apart; samples 5, 12, 19, 26, 33 hold one bad value each
/// (in channel 4). Good samples carry value 100 + i in channel 0, to be told apart.
void write_session(session::SessionSink& sink, std::int64_t t0) {
  for (int i = 0; i < 40; ++i) {
    GloveSample s;
    s.header().seq(static_cast<std::uint64_t>(i));
    s.header().stamp_ns(t0 + i * 10'000'000);
    s.header().origin_stamp_ns(t0 + i * 10'000'000);
    s.header().source("tester");
    s.model(GLOVE_CYBERGLOVE_RAW22);
    std::vector<double> v(22, 128.0);
    v[0] = 100.0 + i;
    if (i % 7 == 5) v[4] = bad_values()[static_cast<std::size_t>(i / 7)];
    s.values(v);
    s.performed(0);
    sink.add(s, t0 + i * 10'000'000);
  }
  (void)sink.finish();
}

session::RecordingInfo info() {
  session::RecordingInfo r;
  r.host = "test";
  r.teleop_version = "test";
  r.topics = {session::TopicId::kGlove};
  return r;
}

/// A session folder (CSV) or an MCAP session holding the bad samples.
std::string bad_session(bool mcap) {
  const std::int64_t t0 = realtime_ns();
  if (mcap) {
    const std::string path = temp_path("bad.mcap");
    session::McapSessionWriter w(path, info());
    write_session(w, t0);
    return path;
  }
  const std::string dir = temp_path("bad-session");
  session::SessionWriter w(dir, info());
  write_session(w, t0);
  return dir;
}

class BadSession : public ::testing::TestWithParam<bool> {};

TEST_P(BadSession, IsReplayedWithoutASampleOutOfItsModelsRangeEachCountedInTheSummary) {
  const std::string path = bad_session(GetParam());
  TestDomain domain;
  GloveLog log(domain.id());
  Process p(bin("teleop-glove"), {"--domain", domain.str(), "--source", "replay", path,
                                  "--wait-readers", "1", "--wait-timeout", "20"});
  ASSERT_EQ(p.wait(60s), 0) << p.stderr_text();
  ASSERT_TRUE(eventually([&] { return log.count() >= 35; }, 10s)) << p.stderr_text();
  const std::string err = p.stderr_text();
  EXPECT_NE(err.find("published 35 samples"), std::string::npos) << err;
  EXPECT_NE(err.find("refused 5 out of their glove model's range"), std::string::npos) << err;
  // The first refusal is logged with its file and line and the value; the others within the
  // same second are counted, not logged (a flood of bad samples is not a flood of lines).
  EXPECT_NE(err.find("value 4 is nan (expected a raw count 1..255"), std::string::npos) << err;
  const std::lock_guard lock(log.mutex);
  ASSERT_EQ(log.samples.size(), 35u);
  std::size_t next = 0;
  for (const GloveSample& s : log.samples) {
    while (next % 7 == 5) ++next;  // the bad ones are never published
    EXPECT_EQ(s.values()[0], 100.0 + static_cast<double>(next));
    for (const double v : s.values()) EXPECT_TRUE(v >= 1.0 && v <= 255.0) << v;
    ++next;
  }
}

TEST_P(BadSession, IsRefusedByInspectNamingTheFirstBadSampleAndTheirCount) {
  const std::string path = bad_session(GetParam());
  Process p(bin("teleop-record"), {"--inspect", path});
  EXPECT_EQ(p.wait(30s), 1) << p.stderr_text();
  const std::string err = p.stderr_text();
  EXPECT_NE(err.find("value 4 is nan (expected a raw count 1..255): 5 glove samples are out of "
                     "their model's range"),
            std::string::npos)
      << err;
  // The line: the CSV file's line 7 (the header, then samples 0..5), the MCAP's message 6
  // (messages count from 1).
  EXPECT_NE(err.find(GetParam() ? "bad.mcap:6:" : "glove.csv:7:"), std::string::npos) << err;
}

INSTANTIATE_TEST_SUITE_P(CsvAndMcap, BadSession, ::testing::Values(false, true),
                         [](const auto& i) { return i.param ? "Mcap" : "Csv"; });

/// A glove SDK's sender: one socket.
class Sender {
 public:
  explicit Sender(int port) : fd_(::socket(AF_INET, SOCK_DGRAM, 0)) {
    to_.sin_family = AF_INET;
    to_.sin_port = htons(static_cast<std::uint16_t>(port));
    to_.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  }
  ~Sender() { ::close(fd_); }
  Sender(const Sender&) = delete;
  Sender& operator=(const Sender&) = delete;
  bool send(const std::vector<std::uint8_t>& b) {
    return ::sendto(fd_, b.data(), b.size(), 0, reinterpret_cast<sockaddr*>(&to_), sizeof to_) ==
           static_cast<ssize_t>(b.size());
  }

 private:
  int fd_;
  sockaddr_in to_{};
};

/// A joint-angle datagram whose values 0 and 1 carry its seq (in thousandths of a rad: seq %
/// 1000 and seq / 1000, within the model's 2 pi for any seq below 6 million).
gloves::GloveDatagram angles(std::uint64_t seq) {
  gloves::GloveDatagram d;
  d.model = gloves::DatagramModel::kJointAngles20;
  d.seq = seq;
  d.values.assign(20, 0.2);
  d.values[0] = static_cast<double>(seq % 1000) * 1e-3;
  d.values[1] = static_cast<double>(seq / 1000) * 1e-3;
  return d;
}
/// The datagram seq a published sample came from.
std::uint64_t seq_of(const GloveSample& s) {
  return static_cast<std::uint64_t>(std::llround(s.values()[0] * 1e3)) +
         1000 * static_cast<std::uint64_t>(std::llround(s.values()[1] * 1e3));
}

TEST(GloveDatagramFlood, ReachesTheTopicAtTheConfiguredRateTheLatestWinning) {
  TestDomain domain;
  int port = 0;
  {
    gloves::UdpGloveSocket s("127.0.0.1", 0);
    port = s.port();
  }
  GloveLog log(domain.id());
  Process p(bin("teleop-glove"), {"--domain", domain.str(), "--port", std::to_string(port),
                                  "--rate", "100"});
  ASSERT_TRUE(eventually([&] { return p.stderr_text().find("glove datagrams on udp") != std::string::npos; }, 10s))
      << p.stderr_text();
  Sender sender(port);
  std::uint64_t seq = 1;
  // Until the reader has a sample (discovery), at a gentle rate.
  ASSERT_TRUE(eventually([&] {
    (void)sender.send(gloves::encode_datagram(angles(seq++)));
    return log.count() > 0;
  }, 20s)) << p.stderr_text();
  // The flood: 20 000 datagrams as fast as this machine sends them (the tester's 20 500/s).
  const std::uint64_t first_flood = seq;
  for (int i = 0; i < 20'000; ++i) (void)sender.send(gloves::encode_datagram(angles(seq++)));
  const std::uint64_t last_flood = seq - 1;
  // A full receive buffer drops the flood's tail on a loaded machine, so which flood datagram
  // came last to teleop-glove is not known here. One datagram after the flood, sent again
  // (newer) until one gets through, must be published and be the last sample: nothing held
  // back from the flood comes after it.
  bool trailer_last = false;
  for (int attempt = 0; attempt < 10 && !trailer_last; ++attempt) {
    const std::uint64_t trailer = seq++;
    (void)sender.send(gloves::encode_datagram(angles(trailer)));
    trailer_last = eventually([&] {
      const std::lock_guard lock(log.mutex);
      return seq_of(log.samples.back()) == trailer;
    }, 2s);
  }
  ASSERT_TRUE(trailer_last) << p.stderr_text();
  ASSERT_EQ(p.stop(10s), 0) << p.stderr_text();
  const std::lock_guard lock(log.mutex);
  // Every sample a datagram that was sent, each newer than the one before.
  for (std::size_t i = 1; i < log.samples.size(); ++i) {
    EXPECT_GT(seq_of(log.samples[i]), seq_of(log.samples[i - 1])) << i;
    EXPECT_GT(log.samples[i].header().seq(), log.samples[i - 1].header().seq()) << i;
  }
  std::vector<const GloveSample*> flood;
  for (const GloveSample& s : log.samples) {
    if (seq_of(s) >= first_flood && seq_of(s) <= last_flood) flood.push_back(&s);
  }
  ASSERT_GE(flood.size(), 1u);
  // At most 100 a second plus the burst of 0.1 s (10), counted by the publisher's own stamps
  // over the span they cover (they are read just after each publish decision: another 0.1 s of
  // slack for a process held off the CPU between the two).
  const double span_s =
      static_cast<double>(flood.back()->header().stamp_ns() - flood.front()->header().stamp_ns()) *
      1e-9;
  EXPECT_LE(static_cast<double>(flood.size()), 100.0 * (span_s + 0.1) + 10.0)
      << flood.size() << " samples of the flood published over " << span_s << " s";
  // The latest wins: a held datagram is replaced by each newer one, so the published ones
  // skip most of the flood. Had the first held one been kept instead, they would follow each
  // other (seq +1 each). (One alone, when the trailer superseded the last one held, shows
  // nothing either way.)
  if (flood.size() >= 2) {
    EXPECT_GT(seq_of(*flood.back()) - seq_of(*flood.front()), 5 * (flood.size() - 1))
        << flood.size() << " samples of the flood published, seq " << seq_of(*flood.front())
        << " to " << seq_of(*flood.back());
  }
  const std::string err = p.stderr_text();
  EXPECT_NE(err.find("superseded by a newer one (at most 100 a second)"), std::string::npos) << err;
}

struct WristLog {
  explicit WristLog(int domain)
      : participant({domain, "", "wrist-sources-test"}),
        reader(participant, dds::kWrist, [this](const WristPose& w, const dds::SampleMeta&) {
          const std::lock_guard lock(mutex);
          samples.push_back(w);
        }) {}
  std::size_t count() {
    const std::lock_guard lock(mutex);
    return samples.size();
  }
  std::mutex mutex;
  std::vector<WristPose> samples;
  dds::Participant participant;
  dds::Reader<WristPosePubSubType> reader;
};

/// Sample i's x: 0.01 i m, but 1e9 m for sample 7 and -50 m for sample 21: well-formed numbers
/// (finite, with a unit quaternion) that no wrist is at.
double wrist_x(int i) { return i == 7 ? 1e9 : i == 21 ? -50.0 : 0.01 * i; }

/// 30 wrist samples 10 ms apart, as a plain wrist CSV, a session folder or an MCAP session.
std::string bad_wrist_file(const std::string& kind) {
  if (kind == "PlainCsv") {
    const std::string csv = temp_path("wrist.csv");
    std::ofstream out(csv);
    out << "stamp_ns,x,y,z,qw,qx,qy,qz,deadman\n";
    for (int i = 0; i < 30; ++i) {
      out << 1'000'000'000LL + i * 10'000'000LL << "," << wrist_x(i) << ",0.1,0.2,1,0,0,0,1\n";
    }
    return csv;
  }
  const std::int64_t t0 = realtime_ns();
  session::RecordingInfo r = info();
  r.topics = {session::TopicId::kWrist};
  const auto write = [&](session::SessionSink& sink) {
    for (int i = 0; i < 30; ++i) {
      WristPose w;
      w.header().seq(static_cast<std::uint64_t>(i));
      w.header().stamp_ns(t0 + i * 10'000'000);
      w.header().origin_stamp_ns(t0 + i * 10'000'000);
      w.header().source("tester");
      w.pose().position().x(wrist_x(i));
      w.pose().position().y(0.1);
      w.pose().position().z(0.2);
      w.pose().orientation().w(1.0);
      w.deadman(true);
      sink.add(w, t0 + i * 10'000'000);
    }
    (void)sink.finish();
  };
  if (kind == "Mcap") {
    const std::string path = temp_path("bad-wrist.mcap");
    session::McapSessionWriter w(path, r);
    write(w);
    return path;
  }
  const std::string dir = temp_path("bad-wrist-session");
  session::SessionWriter w(dir, r);
  write(w);
  return dir;
}

class BadWrist : public ::testing::TestWithParam<std::string> {};

TEST_P(BadWrist, IsReplayedWithoutASampleThatIsNoWristPoseEachCountedInTheSummary) {
  const std::string path = bad_wrist_file(GetParam());
  TestDomain domain;
  WristLog log(domain.id());
  Process p(bin("teleop-tracker"), {"--domain", domain.str(), "--replay", path, "--wait-readers",
                                    "1", "--wait-timeout", "20"});
  ASSERT_EQ(p.wait(60s), 0) << p.stderr_text();
  ASSERT_TRUE(eventually([&] { return log.count() >= 28; }, 10s)) << p.stderr_text();
  const std::string err = p.stderr_text();
  EXPECT_NE(err.find("published 28 samples; refused 2"), std::string::npos) << err;
  EXPECT_NE(err.find("position x is 1e+09 m (expected finite, within 10 m"), std::string::npos)
      << err;
  const std::lock_guard lock(log.mutex);
  ASSERT_EQ(log.samples.size(), 28u);
  int next = 0;
  for (const WristPose& w : log.samples) {
    while (next == 7 || next == 21) ++next;  // the refused ones are never published
    EXPECT_DOUBLE_EQ(w.pose().position().x(), wrist_x(next)) << "sample " << next;
    ++next;
  }
}

INSTANTIATE_TEST_SUITE_P(PlainCsvSessionAndMcap, BadWrist,
                         ::testing::Values("PlainCsv", "Session", "Mcap"),
                         [](const auto& i) { return i.param; });

/// --inspect reads sessions (a plain wrist CSV is no session).
class BadWristSession : public ::testing::TestWithParam<std::string> {};

TEST_P(BadWristSession, IsRefusedByInspectNamingTheFirstBadSampleAndTheirCount) {
  const std::string path = bad_wrist_file(GetParam());
  Process p(bin("teleop-record"), {"--inspect", path});
  EXPECT_EQ(p.wait(30s), 1) << p.stderr_text();
  const std::string err = p.stderr_text();
  EXPECT_NE(err.find("wrist sample position x is 1e+09 m (expected finite, within 10 m of the "
                     "tracker's origin): 2 wrist samples are no wrist pose in this file"),
            std::string::npos)
      << err;
  // The CSV file's line 9 (the header, then samples 0..7), the MCAP's message 8.
  EXPECT_NE(err.find(GetParam() == "Mcap" ? "bad-wrist.mcap:8:" : "wrist.csv:9:"),
            std::string::npos)
      << err;
}

INSTANTIATE_TEST_SUITE_P(SessionAndMcap, BadWristSession, ::testing::Values("Session", "Mcap"),
                         [](const auto& i) { return i.param; });

}  // namespace
}  // namespace teleop::testing
