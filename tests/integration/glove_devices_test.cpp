// Real glove inputs of teleop-glove, each against a stand-in the test creates: a SIMULATED
// CyberGlove on a pseudo-terminal (support/sim_cyberglove.hpp) with the device's faults, and
// glove datagrams on UDP from the test and from the documented Python sender. What the
// process publishes on teleop/glove is read by a real DDS reader and compared with what the
// stand-in sent, value for value.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <optional>
#include <sstream>
#include <vector>

#include "support/process.hpp"
#include "support/sim_cyberglove.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/gloves/cyberglove.hpp"
#include "teleop/gloves/udp_glove.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

std::string bin(const std::string& name) { return bin_dir() + "/" + name; }

/// Every glove sample published on the domain.
struct GloveLog {
  explicit GloveLog(int domain)
      : participant({domain, "", "glove-devices-test"}),
        reader(participant, dds::kGlove, [this](const GloveSample& s, const dds::SampleMeta&) {
          const std::lock_guard lock(mutex);
          samples.push_back(s);
        }) {}
  std::size_t count() {
    const std::lock_guard lock(mutex);
    return samples.size();
  }
  std::vector<GloveSample> copy() {
    const std::lock_guard lock(mutex);
    return samples;
  }
  /// How many samples were stamped (CLOCK_REALTIME, by the glove) after `t_ns`.
  std::size_t stamped_after(std::int64_t t_ns) {
    const std::lock_guard lock(mutex);
    return static_cast<std::size_t>(std::count_if(samples.begin(), samples.end(), [&](const auto& s) {
      return s.header().stamp_ns() > t_ns;
    }));
  }
  std::mutex mutex;
  std::vector<GloveSample> samples;
  dds::Participant participant;
  dds::Reader<GloveSamplePubSubType> reader;
};

/// The glove's sensor bytes behind a published sample, through the channel map: a sample
/// holds the channels the map feeds, in channel order (22, or 18 without the DIP ones).
std::vector<std::uint8_t> native_of(const GloveSample& s, int sensors) {
  const gloves::ChannelMap map = gloves::default_channel_map(sensors);
  std::vector<std::uint8_t> native(static_cast<std::size_t>(sensors), 0);
  std::size_t k = 0;
  for (std::size_t c = 0; c < map.size(); ++c) {
    if (map[c] < 0) continue;
    native[static_cast<std::size_t>(map[c])] = static_cast<std::uint8_t>(s.values()[k++]);
  }
  return native;
}

/// Every sample is a record the glove sent, in the order sent, none twice: no garbage and
/// nothing made up. Returns how many records were sent from the first sample received to the
/// last (the first few published may reach no reader: discovery takes a moment).
std::size_t expect_samples_are_sent_records(const std::vector<GloveSample>& samples,
                                            const std::vector<std::vector<std::uint8_t>>& sent,
                                            int sensors) {
  std::size_t next = 0;
  std::optional<std::size_t> first;
  // An 18-sensor glove is a model of its own: 18 values, none of them a marker.
  const GloveModel model = sensors == 18 ? GLOVE_CYBERGLOVE_RAW18 : GLOVE_CYBERGLOVE_RAW22;
  const std::size_t count = sensors == 18 ? 18u : 22u;
  for (const GloveSample& s : samples) {
    EXPECT_EQ(s.model(), model);
    EXPECT_EQ(s.values().size(), count);
    if (s.values().size() != count) return 0;
    for (const double v : s.values()) EXPECT_TRUE(v >= 1.0 && v <= 254.0) << v;
    const std::vector<std::uint8_t> native = native_of(s, sensors);
    const auto it = std::find(sent.begin() + static_cast<std::ptrdiff_t>(next), sent.end(), native);
    EXPECT_NE(it, sent.end()) << "sample seq " << s.header().seq() << " is no record the glove sent";
    if (it == sent.end()) return 0;
    if (!first) first = static_cast<std::size_t>(it - sent.begin());
    next = static_cast<std::size_t>(it - sent.begin()) + 1;
  }
  return next - first.value_or(0);
}

class CyberGlove : public ::testing::Test {
 protected:
  TestDomain domain;
  std::string link = temp_path("ttyCyberGlove");
};

TEST_F(CyberGlove, PublishesEveryRecordAndSurvivesNoiseSilenceTheGloveOutOfItsUnitAndAnUnplug) {
  SimulatedCyberGlove glove(link, 22);
  GloveLog log(domain.id());
  Process p(bin("teleop-glove"),
            {"--domain", domain.str(), "--source", "cyberglove", "--device", link, "--rate", "100"});
  ASSERT_TRUE(eventually([&] { return log.count() >= 100; }, 10s)) << p.stderr_text();
  EXPECT_NE(p.stderr_text().find("connected to the CyberGlove on " + link +
                                 ": 22 sensors, right hand, streaming at 100"),
            std::string::npos)
      << p.stderr_text();

  // Line noise: a run with no NUL, bytes with NULs among them, a record cut short, a
  // record broken by a stray NUL. Records keep coming after each.
  const auto records_resume = [&](const char* after) {
    const std::size_t n = log.count();
    return wait_until([&] { return log.count() >= n + 3; }, 5s,
                      std::string("three samples after ") + after);
  };
  glove.inject(std::vector<std::uint8_t>(80, 'G'));
  ASSERT_TRUE(records_resume("a run with no NUL")) << p.stderr_text();
  glove.inject({0x00, 'S', 0x10, 0x00, 0x47, 0x53, 0x00, 0x01});
  ASSERT_TRUE(records_resume("bytes with NULs")) << p.stderr_text();
  glove.cut_next_record(9);
  ASSERT_TRUE(records_resume("a record cut short")) << p.stderr_text();
  std::vector<std::uint8_t> broken{'S'};
  for (int i = 0; i < 10; ++i) broken.push_back(7);
  broken.push_back(0x00);
  glove.inject(broken);
  const std::size_t after_noise = log.count();
  ASSERT_TRUE(eventually([&] { return log.count() >= after_noise + 50; }, 5s)) << p.stderr_text();

  // Silence: nothing is published, the glove is reported and reconnected when it speaks.
  // (What the glove publishes while it should not is a sample stamped after the report: a
  // sample stamped before it may still be on its way.)
  glove.set_silent(true);
  ASSERT_TRUE(wait_until(
      [&] { return p.stderr_text().find("no record from the CyberGlove for 0.5 s") != std::string::npos; },
      5s, "the glove's silence reported"))
      << p.stderr_text();
  const std::int64_t silence_seen = realtime_ns();
  std::this_thread::sleep_for(700ms);  // not a wait: the SIMULATED glove stays silent
  EXPECT_EQ(log.stamped_after(silence_seen), 0u) << "samples published while the glove was silent";
  const std::size_t at_silence = log.count();
  glove.set_silent(false);
  ASSERT_TRUE(eventually([&] { return log.count() >= at_silence + 50; }, 5s)) << p.stderr_text();

  // The glove pulled out of its interface unit: nothing published until it is back.
  glove.set_glove_out(true);
  ASSERT_TRUE(wait_until(
      [&] { return p.stderr_text().find("not plugged into its interface unit") != std::string::npos; },
      5s, "the glove out of its unit reported"))
      << p.stderr_text();
  const std::int64_t out_seen = realtime_ns();
  std::this_thread::sleep_for(500ms);  // not a wait: the SIMULATED glove stays out
  EXPECT_EQ(log.stamped_after(out_seen), 0u) << "samples published while the glove was out";
  const std::size_t at_out = log.count();
  glove.set_glove_out(false);
  ASSERT_TRUE(eventually([&] { return log.count() >= at_out + 50; }, 5s)) << p.stderr_text();

  // Unplugged: the device disappears; the process keeps running and retrying, and resumes
  // when it is plugged back in, with no restart.
  glove.unplug();
  ASSERT_TRUE(wait_until(
      [&] { return p.stderr_text().find("the device went away") != std::string::npos; }, 5s,
      "the unplug reported"))
      << p.stderr_text();
  const std::int64_t unplug_seen = realtime_ns();
  std::this_thread::sleep_for(1000ms);  // not a wait: the SIMULATED glove stays unplugged
  EXPECT_EQ(log.stamped_after(unplug_seen), 0u) << "samples published while unplugged";
  EXPECT_TRUE(p.running());
  const std::size_t at_unplug = log.count();
  glove.replug();
  ASSERT_TRUE(eventually([&] { return log.count() >= at_unplug + 50; }, 5s)) << p.stderr_text();
  EXPECT_NE(p.stderr_text().find("reconnected to the CyberGlove"), std::string::npos);

  ASSERT_EQ(p.stop(5s), 0) << p.stderr_text();
  const std::vector<GloveSample> samples = log.copy();
  const std::size_t covered = expect_samples_are_sent_records(samples, glove.sent(), 22);
  // Nearly every whole record from the first received to the last reached the reader: those
  // lost are the ones around the noise and in flight at each fault.
  EXPECT_GE(samples.size() + 30, covered) << samples.size() << " of " << covered;
  const std::string err = p.stderr_text();
  const std::size_t summary = err.find("published ");
  ASSERT_NE(summary, std::string::npos) << err;
  // The noise was seen and counted, not published: "N garbled frames" with N > 0.
  std::istringstream in(err.substr(err.find("; ", summary) + 2));
  std::size_t garbled = 0;
  in >> garbled;
  EXPECT_GT(garbled, 0u) << err.substr(summary);
  EXPECT_NE(err.find("runs of line noise dropped"), std::string::npos);
}

TEST_F(CyberGlove, AnEighteenSensorGloveIsPublishedAsItsOwnModelOf18Values) {
  SimulatedCyberGlove glove(link, 18);
  GloveLog log(domain.id());
  Process p(bin("teleop-glove"), {"--domain", domain.str(), "--device", link, "--mode", "poll",
                                  "--rate", "50"});
  ASSERT_TRUE(eventually([&] { return log.count() >= 40; }, 10s)) << p.stderr_text();
  ASSERT_EQ(p.stop(5s), 0) << p.stderr_text();
  EXPECT_NE(p.stderr_text().find("18 sensors, right hand, polled; no DIP sensors: published as "
                                 "cyberglove_raw18 (18 values"),
            std::string::npos)
      << p.stderr_text();
  // 50 Hz at 115200 baud: within the line's 548.6 records a second.
  EXPECT_EQ(p.stderr_text().find("more than the line carries"), std::string::npos)
      << p.stderr_text();
  const std::vector<GloveSample> samples = log.copy();
  // Polled: every record asked for and answered is published.
  EXPECT_EQ(samples.size(), expect_samples_are_sent_records(samples, glove.sent(), 18));
}

TEST_F(CyberGlove, ARateBeyondTheLinesCapacityIsWarnedOfNamingTheRateItsBaudAllows) {
  SimulatedCyberGlove glove(link, 22);
  Process p(bin("teleop-glove"), {"--domain", domain.str(), "--device", link, "--baud", "9600",
                                  "--rate", "100"});
  const std::string warning =
      "a rate of 100 Hz is more than the line carries: at 9600 baud a record of 22 sensors (25 "
      "bytes of 10 bits) comes at most 38.4 times a second";
  ASSERT_TRUE(eventually([&] { return p.stderr_text().find(warning) != std::string::npos; }, 10s))
      << p.stderr_text();
  ASSERT_EQ(p.stop(5s), 0) << p.stderr_text();
  // Once, not at each reconnect (a rate the line carries: no warning, the 18-sensor test).
  const std::string err = p.stderr_text();
  EXPECT_EQ(err.find(warning), err.rfind(warning)) << err;
}

TEST_F(CyberGlove, AbsentAtStartItIsWaitedForAndAPathThatIsNoTerminalIsRefusedInTheLog) {
  // The glove plugged in after the driver started: no exit, a warning, then samples.
  GloveLog log(domain.id());
  Process p(bin("teleop-glove"), {"--domain", domain.str(), "--device", link});
  ASSERT_TRUE(eventually([&] { return p.stderr_text().find("cannot open") != std::string::npos; }, 5s))
      << p.stderr_text();
  EXPECT_NE(p.stderr_text().find("No such file or directory; publishing nothing, retrying every 0.5 s"),
            std::string::npos)
      << p.stderr_text();
  SimulatedCyberGlove glove(link, 22);
  ASSERT_TRUE(eventually([&] { return log.count() >= 20; }, 10s)) << p.stderr_text();
  ASSERT_EQ(p.stop(5s), 0);

  const std::string file = temp_path("not-a-tty");
  std::ofstream(file) << "hello";
  Process q(bin("teleop-glove"), {"--domain", domain.str(), "--device", file, "--duration", "1"});
  ASSERT_EQ(q.wait(10s), 0) << q.stderr_text();
  EXPECT_NE(q.stderr_text().find(file + ": not a serial port"), std::string::npos) << q.stderr_text();
  EXPECT_NE(q.stderr_text().find("published 0 samples"), std::string::npos) << q.stderr_text();
}

TEST_F(CyberGlove, ASecondReaderOfThePortIsKeptOutUntilTheFirstLetsGo) {
  // Two drivers on one port would each read half the glove's bytes: records cut short on
  // both. The second waits, saying why, and takes over when the first ends.
  SimulatedCyberGlove glove(link, 22);
  GloveLog log(domain.id());
  Process first(bin("teleop-glove"), {"--domain", domain.str(), "--device", link});
  ASSERT_TRUE(eventually([&] { return log.count() >= 20; }, 10s)) << first.stderr_text();
  Process second(bin("teleop-glove"), {"--domain", domain.str(), "--device", link});
  ASSERT_TRUE(eventually([&] {
    return second.stderr_text().find(link + ": in use: another program holds its lock") != std::string::npos;
  }, 5s)) << second.stderr_text();
  // While the first reads 20 more records, the second stays out.
  const std::size_t held = log.count();
  ASSERT_TRUE(wait_until([&] { return log.count() >= held + 20; }, 5s,
                         "20 more samples of the first glove process"))
      << first.stderr_text();
  EXPECT_EQ(second.stderr_text().find("connected to the CyberGlove"), std::string::npos) << second.stderr_text();
  ASSERT_EQ(first.stop(5s), 0) << first.stderr_text();
  const std::size_t before = log.count();
  ASSERT_TRUE(eventually([&] { return log.count() >= before + 20; }, 10s)) << second.stderr_text();
  EXPECT_NE(second.stderr_text().find("connected to the CyberGlove on " + link), std::string::npos)
      << second.stderr_text();
  ASSERT_EQ(second.stop(5s), 0) << second.stderr_text();
  // Whatever either published is a whole record the glove sent, in order.
  EXPECT_GT(expect_samples_are_sent_records(log.copy(), glove.sent(), 22), 40u);
}

TEST_F(CyberGlove, AGloveOfAnotherSensorCountIsRefusedNamingItAndNothingIsPublished) {
  SimulatedCyberGlove glove(link, 20);
  GloveLog log(domain.id());
  Process p(bin("teleop-glove"), {"--domain", domain.str(), "--device", link, "--duration", "1.5"});
  ASSERT_EQ(p.wait(10s), 0) << p.stderr_text();
  EXPECT_NE(p.stderr_text().find("the glove has 20 sensors (?S); this driver knows the 18- and "
                                 "22-sensor CyberGloves"),
            std::string::npos)
      << p.stderr_text();
  EXPECT_NE(p.stderr_text().find("published 0 samples"), std::string::npos) << p.stderr_text();
  EXPECT_EQ(log.count(), 0u);
  EXPECT_EQ(glove.stream_starts(), 0);
}

TEST_F(CyberGlove, LiveCalibrationRunsOnIt) {
  SimulatedCyberGlove glove(link, 18);
  const std::string out = temp_path("carol.yaml");
  Process calibrate(bin("teleop-calibrate"), {"--domain", domain.str(), "--user", "carol", "--out", out});
  Process p(bin("teleop-glove"), {"--domain", domain.str(), "--device", link});
  ASSERT_EQ(calibrate.wait(90s), 0) << calibrate.stderr_text() << p.stderr_text();
  ASSERT_EQ(p.stop(5s), 0);
  // The sweep covers 1..254 on every sensor the glove has; its four DIP channels are not in
  // its samples (cyberglove_raw18): absent, they keep the nominal range.
  EXPECT_NE(calibrate.stdout_text().find("18 of 22 channels calibrated; absent (no such "
                                         "sensor): 8 12 16 20\n"),
            std::string::npos)
      << calibrate.stdout_text() << calibrate.stderr_text();
  const std::string yaml = slurp(out);
  EXPECT_NE(yaml.find("unmoved_channels: []"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("# Channels the glove does not have (its samples lack them): 8, 12, 16, 20"),
            std::string::npos)
      << yaml;
}

TEST_F(CyberGlove, DrivesTheSimulatedHandAndAnUnplugPutsItInItsSafePoseUntilTheGloveIsBack) {
  // The whole robot side on an 18-sensor glove: its absent DIP channels must not stop the
  // mapping, and a glove that goes away must stop the hand as a dead glove process does.
  SimulatedCyberGlove glove(link, 18);
  std::mutex mutex;
  std::vector<std::pair<std::int64_t, HandStatus>> states;  // (monotonic ns, status)
  dds::Participant observer({domain.id(), "", "glove-devices-observer"});
  dds::Reader<HandStatePubSubType> reader(observer, dds::kHandState,
                                          [&](const HandState& h, const dds::SampleMeta&) {
                                            const std::lock_guard lock(mutex);
                                            states.emplace_back(monotonic_ns(), h.status());
                                          });
  const auto status_since = [&](std::int64_t t, HandStatus want) {
    const std::lock_guard lock(mutex);
    return std::any_of(states.begin(), states.end(),
                       [&](const auto& s) { return s.first > t && s.second == want; });
  };
  const std::vector<std::string> on{"--domain", domain.str()};
  const auto args = [&](std::vector<std::string> a) {
    a.insert(a.end(), on.begin(), on.end());
    return a;
  };
  Process sim(bin("teleop-hand-sim"), args({"--hand", "sah"}));
  Process server(bin("teleop-hand-server"), args({"--hand", "sah"}));
  Process mapper(bin("teleop-mapper"), args({"--mapping", "hybrid"}));
  Process p(bin("teleop-glove"), args({"--device", link}));
  ASSERT_TRUE(eventually([&] { return status_since(0, HAND_OK); }, 15s))
      << p.stderr_text() << mapper.stderr_text() << server.stderr_text();
  const std::int64_t unplugged = monotonic_ns();
  glove.unplug();
  ASSERT_TRUE(eventually([&] { return status_since(unplugged, HAND_SAFE_POSE); }, 5s))
      << server.stderr_text();
  const std::int64_t replugged = monotonic_ns();
  glove.replug();
  ASSERT_TRUE(eventually([&] { return status_since(replugged, HAND_OK); }, 10s))
      << p.stderr_text() << server.stderr_text();
  EXPECT_TRUE(p.running() && mapper.running() && server.running() && sim.running());
  // The mapper refused none of the 18-sensor glove's samples (cyberglove_raw18).
  ASSERT_EQ(mapper.stop(5s), 0) << mapper.stderr_text();
  EXPECT_NE(mapper.stderr_text().find("rejected 0 glove"), std::string::npos) << mapper.stderr_text();
}

TEST_F(CyberGlove, TheDemoRunsOnItInsteadOfTheSyntheticOperator) {
  SimulatedCyberGlove glove(link, 22);
  Process demo(source_dir() + "/deploy/demo.sh",
               {"--no-setup", "--no-build", "--build-dir", std::string(TELEOP_BIN_DIR) + "/..",
                "--duration", "4", "--domain", domain.str(), "--glove-args", "--device " + link});
  const auto code = demo.wait(60s);
  ASSERT_TRUE(code.has_value()) << "the demo did not finish";
  ASSERT_EQ(*code, 0) << demo.stdout_text() << demo.stderr_text();
  const std::string out = demo.stdout_text();
  EXPECT_NE(out.find("glove: the CyberGlove on " + link + " (115200 baud, streaming at 100 Hz"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("0 garbled frames"), std::string::npos) << out;
  EXPECT_GT(glove.records_sent(), 300u);
}

TEST(GloveOptions, AnOptionOfAnotherSourceOrTwoSourcesAtOnceAreRefusedWithExitCode2) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"--device", "/dev/ttyUSB0", "--port", "9870"}, "not both"},
      {{"--source", "synthetic", "--device", "/dev/ttyUSB0"}, "--device: got given with --source synthetic"},
      {{"--port", "9870", "--baud", "9600"}, "--baud: got given with --source udp"},
      {{"--device", "/dev/ttyUSB0", "--bind", "0.0.0.0"}, "--bind: got given with --source cyberglove"},
      {{"--port", "9870", "--bind", "localhost"}, "--bind: got localhost, expected an IPv4 address"},
      {{"--device", "/dev/ttyUSB0", "--rate", "500"}, "at most 150 Hz for a CyberGlove"},
      {{"--device", "/dev/ttyUSB0", "--baud", "12345"}, "--baud"},
      {{"--device", "/dev/ttyUSB0", "--mode", "push"}, "--mode"},
      {{"--port", "9870", "--rate", "2000"}, "at most 1000 samples a second for glove datagrams"},
  };
  for (const auto& [args, expected] : cases) {
    Process p(bin("teleop-glove"), args);
    EXPECT_EQ(p.wait(10s), 2) << args[0] << " " << args[1];
    EXPECT_NE(p.stderr_text().find(expected), std::string::npos) << p.stderr_text();
  }
}

// --- glove datagrams ------------------------------------------------------------------------

/// A glove SDK's sender: one socket, so one source address and port for all it sends.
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
  void send(const std::vector<std::uint8_t>& b) {
    ASSERT_EQ(::sendto(fd_, b.data(), b.size(), 0, reinterpret_cast<sockaddr*>(&to_), sizeof to_),
              static_cast<ssize_t>(b.size()));
  }

 private:
  int fd_;
  sockaddr_in to_{};
};

/// A free UDP port on loopback (bound, then released).
int free_port() {
  gloves::UdpGloveSocket s("127.0.0.1", 0);
  return s.port();
}

gloves::GloveDatagram angles(std::uint64_t seq, double base) {
  gloves::GloveDatagram d;
  d.model = gloves::DatagramModel::kJointAngles20;
  d.seq = seq;
  for (int i = 0; i < 20; ++i) d.values.push_back(base + 0.01 * i);
  return d;
}

TEST(GloveDatagrams, OnlyWellFormedInOrderDatagramsOfOneSenderArePublished) {
  TestDomain domain;
  const int port = free_port();
  GloveLog log(domain.id());
  Process p(bin("teleop-glove"), {"--domain", domain.str(), "--port", std::to_string(port)});
  ASSERT_TRUE(eventually([&] { return p.stderr_text().find("glove datagrams on udp") != std::string::npos; }, 5s));
  // Datagrams are sent until the reader has the first one (discovery takes a moment).
  Sender sender(port);
  std::uint64_t seq = 0;
  ASSERT_TRUE(eventually([&] {
    sender.send(gloves::encode_datagram(angles(seq++, 0.1)));
    return log.count() > 0;
  }, 10s)) << p.stderr_text();
  const std::uint64_t first = seq;
  std::vector<std::uint8_t> good = gloves::encode_datagram(angles(first, 0.5));
  sender.send(good);                                                // published
  sender.send(std::vector<std::uint8_t>(good.begin(), good.begin() + 30));  // short
  sender.send(gloves::encode_datagram(angles(first, 0.6)));         // duplicate seq
  sender.send(gloves::encode_datagram(angles(first - 1, 0.7)));     // late
  gloves::GloveDatagram nan = angles(first + 1, 0.8);
  nan.values[4] = std::numeric_limits<double>::quiet_NaN();
  sender.send(gloves::encode_datagram(nan));                        // non-finite
  std::vector<std::uint8_t> magic = gloves::encode_datagram(angles(first + 2, 0.9));
  magic[1] = 'X';
  sender.send(magic);                                               // not ours
  gloves::GloveDatagram future = angles(first + 3, 1.0);
  future.stamp_ns = 4'000'000'000'000'000'000;                        // another clock
  sender.send(gloves::encode_datagram(future));
  Sender other(port);
  other.send(gloves::encode_datagram(angles(first + 5, 1.2)));        // another sender
  sender.send(gloves::encode_datagram(angles(first + 10, 1.1)));    // a gap: published
  // The gap's datagram, the last sent, published after all the others (one sender's
  // datagrams are taken in order).
  ASSERT_TRUE(wait_until(
      [&] {
        const std::vector<GloveSample> s = log.copy();
        return !s.empty() && s.back().values().size() == 20 && s.back().values()[0] == 1.1;
      },
      5s, "the sample of the datagram after the gap"))
      << p.stderr_text();
  ASSERT_EQ(p.stop(5s), 0) << p.stderr_text();
  const std::vector<GloveSample> samples = log.copy();
  // The datagrams sent until the reader had the first (values from 0.1) come first, then
  // exactly the two published here.
  std::size_t before = 0;
  while (before < samples.size() && samples[before].values().size() == 20 &&
         samples[before].values()[0] == 0.1) {
    ++before;
  }
  ASSERT_GT(before, 0u);
  ASSERT_EQ(samples.size(), before + 2) << p.stderr_text();
  EXPECT_EQ(samples[before].model(), GLOVE_JOINT_ANGLES20);
  EXPECT_EQ(samples[before].values()[0], 0.5);
  EXPECT_EQ(samples[before + 1].values()[0], 1.1);
  EXPECT_EQ(samples[before + 1].values()[19], 1.1 + 0.19);
  const std::string err = p.stderr_text();
  EXPECT_NE(err.find("dropped 3 malformed, 2 out of order, 1 from another sender, 1 with another clock's stamp"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("30 bytes for 20 values (expected 184)"), std::string::npos) << err;
}

TEST(GloveDatagrams, TheDocumentedPythonSenderDrivesIt) {
  TestDomain domain;
  const int port = free_port();
  GloveLog log(domain.id());
  Process p(bin("teleop-glove"), {"--domain", domain.str(), "--port", std::to_string(port)});
  ASSERT_TRUE(eventually([&] { return p.stderr_text().find("glove datagrams on udp") != std::string::npos; }, 5s));
  Process sender("/usr/bin/python3", {source_dir() + "/docs/examples/glove_udp_sender.py", "--port",
                                      std::to_string(port), "--seconds", "2"});
  ASSERT_EQ(sender.wait(20s), 0) << sender.stderr_text();
  // 2 s at 100 Hz: 200 datagrams, or a few fewer from a loaded machine's timed loop.
  std::size_t sent = 0;
  ASSERT_EQ(std::sscanf(sender.stdout_text().c_str(), "sent %zu glove datagrams", &sent), 1)
      << sender.stdout_text();
  EXPECT_GE(sent, 150u) << sender.stdout_text();
  EXPECT_LE(sent, 200u) << sender.stdout_text();
  // The silence after the last datagram (1 s) is reported: every datagram has been handled.
  EXPECT_TRUE(eventually([&] {
    return p.stderr_text().find("no glove datagram from 127.0.0.1:") != std::string::npos;
  }, 10s)) << p.stderr_text();
  ASSERT_EQ(p.stop(5s), 0) << p.stderr_text();
  const std::vector<GloveSample> samples = log.copy();
  // Discovery may miss the first few; the rest arrive, in order, each a hand of 20 angles.
  EXPECT_GE(samples.size(), 150u);
  EXPECT_LE(samples.size(), sent);
  for (std::size_t i = 1; i < samples.size(); ++i) {
    EXPECT_EQ(samples[i].header().seq(), samples[i - 1].header().seq() + 1);
  }
  double most = 0.0;
  for (const GloveSample& s : samples) {
    ASSERT_EQ(s.values().size(), 20u);
    EXPECT_EQ(s.values()[0], 0.0);  // thumb spread held at 0 by the sender
    most = std::max(most, s.values()[2]);
  }
  EXPECT_GT(most, 0.5) << "the sender's hand closes to 1.2 rad every 4 s";
  EXPECT_NE(p.stderr_text().find("dropped 0 malformed, 0 out of order"), std::string::npos);
}

}  // namespace
}  // namespace teleop::testing
