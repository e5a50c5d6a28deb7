// DDS Security (docs/security.md) with certificates made at test time by
// deploy/security/teleop-security.sh, over UDPv4 on loopback (config/qos/udp_only.xml secured
// per identity: data-sharing and shared memory off, so every sample crosses the socket):
//  - the secured hand pipeline works end to end, and every component says it is secured;
//  - a hand command's payload is readable on the wire without security (positive control)
//    and not with it;
//  - a participant whose certificate comes from another CA, one without security, one
//    with a valid certificate but no permission to publish teleop/hand/command, and one with
//    that certificate and a permission it signed itself never get a command applied by the hand
//    (teleop/hand/state carries the applied command's origin stamp), while the same program with
//    the mapper's identity does (positive control).

#include <arpa/inet.h>
#include <linux/if_ether.h>
#include <linux/if_packet.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>
#include <utility>

#include "support/process.hpp"
#include "teleop/dds/participant.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

constexpr const char* kSecuredLine =
    "security: auth=builtin.PKI-DH, access=builtin.Access-Permissions, crypto=builtin.AES-GCM-GMAC";

std::string script() { return source_dir() + "/deploy/security/teleop-security.sh"; }
std::string udp_only() { return source_dir() + "/config/qos/udp_only.xml"; }

/// Runs teleop-security.sh with `args`; fails the test (with its output) unless it exits 0.
void security_script(std::vector<std::string> args) {
  Process p(script(), std::move(args));
  const auto code = p.wait(120s);
  ASSERT_EQ(code, 0) << p.stdout_text() << p.stderr_text();
}

/// A lab's security directory with the identities `only`, and a QoS file per identity in
/// DIR/qos/ made from udp_only.xml.
std::string make_lab(const std::string& name, const std::string& org, const std::string& only) {
  const std::string dir = temp_path(name);
  security_script({"generate", "--dir", dir, "--org", org, "--days", "2", "--only", only});
  security_script({"profiles", "--dir", dir, "--base", udp_only()});
  return dir;
}

/// The origin stamps of every hand state seen, by this test's secured observer.
struct HandStates {
  std::mutex mutex;
  std::vector<std::int64_t> origins;
  void add(std::int64_t origin) {
    const std::lock_guard lock(mutex);
    origins.push_back(origin);
  }
  /// States whose applied command's origin is in [base, base + 1e9): a commander's.
  std::size_t from(std::int64_t base) {
    const std::lock_guard lock(mutex);
    std::size_t n = 0;
    for (auto o : origins) n += (o >= base && o < base + 1'000'000'000) ? 1 : 0;
    return n;
  }
  /// States of commands made from real operator samples (stamps of this century).
  std::size_t from_operator() {
    const std::lock_guard lock(mutex);
    std::size_t n = 0;
    for (auto o : origins) n += o > 1'000'000'000'000'000'000LL ? 1 : 0;
    return n;
  }
};

class Security : public ::testing::Test {
 protected:
  // One lab per process: a process loads one QoS file (the observer's) once.
  static void SetUpTestSuite() {
    lab_ = make_lab("lab", "teleop-dds test lab", "mapper,hand-server,monitor,glove");
    lab_ok_ = !::testing::Test::HasFatalFailure();
  }
  void SetUp() override { ASSERT_TRUE(lab_ok_) << "making the lab's certificates failed"; }
  static std::string qos(const std::string& identity) { return lab_ + "/qos/" + identity + ".xml"; }
  static inline std::string lab_;

 public:
  static const std::string& lab() { return lab_; }
  static inline bool lab_ok_ = false;
};

TEST_F(Security, SecuredHandPipelineWorksEndToEnd) {
  TestDomain domain;
  dds::Participant observer({domain.id(), qos("monitor"), "security-test"});
  EXPECT_TRUE(observer.secured()) << observer.security();
  HandStates states;
  dds::Reader<HandStatePubSubType> reader(observer, dds::kHandState,
                                          [&](const HandState& s, const dds::SampleMeta&) {
                                            states.add(s.header().origin_stamp_ns());
                                          });

  const auto with = [&](const std::string& identity, std::vector<std::string> extra) {
    extra.insert(extra.end(), {"--domain", domain.str(), "--qos", qos(identity)});
    return extra;
  };
  Process sim("teleop-hand-sim", {"--domain", domain.str()});  // CAN only, no DDS
  Process server("teleop-hand-server", with("hand-server", {}));
  Process mapper("teleop-mapper", with("mapper", {}));
  ASSERT_TRUE(eventually([&] { return reader.matched() >= 1; }, 20s))
      << "the secured hand server's state writer never matched\n"
      << server.stderr_text();
  Process glove("teleop-glove",
                with("glove", {"--rate", "100", "--duration", "4", "--wait-readers", "1"}));
  ASSERT_EQ(glove.wait(30s), 0) << glove.stderr_text();
  EXPECT_TRUE(wait_until([&] { return states.from_operator() >= 200; }, 5s,
                         "200 hand states carrying operator commands"));
  EXPECT_EQ(mapper.stop(3s), 0) << mapper.stderr_text();
  EXPECT_EQ(server.stop(3s), 0) << server.stderr_text();
  EXPECT_EQ(sim.stop(3s), 0) << sim.stderr_text();

  // 400 glove samples; the glove waited for the mapper, so most of them must come through.
  EXPECT_GE(states.from_operator(), 200u) << "too few hand states carried operator commands";
  // Fast DDS 2.9 fails authentication silently: each component says what it runs with.
  for (const Process* p : {&server, &mapper, &glove}) {
    EXPECT_NE(p->stderr_text().find(kSecuredLine), std::string::npos)
        << p->name() << " did not log its security plugins:\n"
        << p->stderr_text();
  }
}

/// Every frame on the loopback interface while it lives (an AF_PACKET socket: needs root or
/// CAP_NET_RAW).
class LoopbackCapture {
 public:
  LoopbackCapture() {
    fd_ = socket(AF_PACKET, SOCK_RAW, htons(ETH_P_ALL));
    if (fd_ < 0) {
      error_ = std::string("AF_PACKET socket: ") + std::strerror(errno);
      return;
    }
    sockaddr_ll addr{};
    addr.sll_family = AF_PACKET;
    addr.sll_protocol = htons(ETH_P_ALL);
    addr.sll_ifindex = static_cast<int>(if_nametoindex("lo"));
    timeval tv{0, 50'000};
    int rcvbuf = 8 << 20;
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
    if (bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
      error_ = std::string("bind to lo: ") + std::strerror(errno);
      return;
    }
    thread_ = std::thread([this] {
      std::vector<char> buf(1 << 16);
      while (!stop_) {
        const ssize_t n = recv(fd_, buf.data(), buf.size(), 0);
        if (n <= 0) continue;
        ++frames_;
        if (bytes_.size() < (256u << 20)) bytes_.append(buf.data(), static_cast<std::size_t>(n));
      }
    });
  }
  ~LoopbackCapture() {
    stop();
    if (fd_ >= 0) close(fd_);
  }
  LoopbackCapture(const LoopbackCapture&) = delete;
  LoopbackCapture& operator=(const LoopbackCapture&) = delete;
  const std::string& error() const { return error_; }
  /// Stops capturing; what was captured.
  const std::string& stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    return bytes_;
  }
  std::size_t frames() const { return frames_; }

 private:
  int fd_ = -1;
  std::string error_;
  std::atomic<bool> stop_{false};
  std::size_t frames_ = 0;
  std::string bytes_;
  std::thread thread_;
};

struct WireRun {
  std::string captured;
  std::uint64_t commands_received = 0;  // by the monitor
  bool monitor_secured = false;
};

/// teleop-test-commander publishes hand commands whose header.source is `canary` to
/// teleop-monitor over UDPv4 on loopback while the loopback interface is captured.
WireRun run_on_the_wire(const std::string& commander_qos, const std::string& monitor_qos,
                        const std::string& canary, const std::string& tag) {
  WireRun run;
  TestDomain domain;
  LoopbackCapture capture;
  if (!capture.error().empty()) {
    ADD_FAILURE() << capture.error();
    return run;
  }
  const std::string report = temp_path(tag + "-report.json");
  Process monitor("teleop-monitor", {"--domain", domain.str(), "--qos", monitor_qos, "--report",
                                     report, "--name", "wire-monitor"});
  // The commander waits for the monitor's reader (--wait-readers 1); what the check needs is
  // 100 of its 200 commands at the monitor, not the last.
  Process commander(
      TELEOP_TEST_COMMANDER,
      {"--domain", domain.str(), "--qos", commander_qos, "--name", "wire-commander", "--source",
       canary, "--origin", "5000000000000", "--duration", "2", "--wait-readers", "1"});
  EXPECT_EQ(commander.wait(30s), 0) << commander.stderr_text();
  EXPECT_EQ(monitor.stop(5s), 0) << monitor.stderr_text();
  run.captured = capture.stop();
  std::ifstream in(report);
  if (!in) {
    ADD_FAILURE() << "no monitor report at " << report;
    return run;
  }
  const nlohmann::json r = nlohmann::json::parse(in);
  run.monitor_secured = r["secured"].get<bool>();
  for (const auto& t : r["topics"]) {
    if (t["topic"] == dds::kHandCommand.name) run.commands_received = t["samples"];
  }
  return run;
}

TEST_F(Security, PayloadsOnTheWireAreNotPlainText) {
  if (geteuid() != 0) GTEST_SKIP() << "capturing loopback frames needs root (AF_PACKET)";
  std::mt19937_64 rng(std::random_device{}());
  const std::string canary = "canary-" + std::to_string(rng());

  // Positive control: the same run without security shows the canary on the wire.
  const WireRun plain = run_on_the_wire(udp_only(), udp_only(), canary, "plain");
  ASSERT_GE(plain.commands_received, 100u) << "the unsecured commands did not flow";
  EXPECT_FALSE(plain.monitor_secured);
  ASSERT_NE(plain.captured.find(canary), std::string::npos)
      << "the canary is not on the wire even without security: the capture sees nothing ("
      << plain.captured.size() << " bytes)";

  const WireRun secured = run_on_the_wire(qos("mapper"), qos("monitor"), canary, "secured");
  ASSERT_GE(secured.commands_received, 100u) << "the secured commands did not flow";
  EXPECT_TRUE(secured.monitor_secured);
  EXPECT_GT(secured.captured.size(), 10'000u) << "the secured run's traffic was not captured";
  EXPECT_EQ(secured.captured.find(canary), std::string::npos)
      << "a secured hand command crossed loopback in plain text";
}

/// A QoS file for the lab's glove identity (its real certificate and key, the lab's CA as
/// identity CA) with a permissions document that grants teleop/hand/command but is signed by
/// a CA of the glove's own making, which it also gives as its permissions CA: every local
/// check passes, so only the remote side's check can stop it.
std::string forge_glove_permissions() {
  const std::string forger = temp_path("forger");
  security_script({"generate", "--dir", forger, "--org", "teleop-dds test lab", "--days", "2",
                   "--only", "glove"});
  security_script({"identity", "--dir", forger, "--name", "glove", "--publish",
                   "teleop/hand/command", "--days", "2"});
  if (::testing::Test::HasFatalFailure()) return "";
  for (const char* f : {"cert.pem", "key.pem"}) {
    std::filesystem::copy_file(Security::lab() + "/identities/glove/" + f,
                               forger + "/identities/glove/" + f,
                               std::filesystem::copy_options::overwrite_existing);
  }
  const std::string out = temp_path("forged-glove.xml");
  security_script(
      {"qos", "--dir", forger, "--identity", "glove", "--base", udp_only(), "--out", out});
  if (::testing::Test::HasFatalFailure()) return "";
  std::ifstream in(out);
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  const std::string key = "<name>dds.sec.auth.builtin.PKI-DH.identity_ca</name>";
  const std::string forger_ca =
      "file://" + std::filesystem::canonical(forger).string() + "/ca/ca.pem";
  const auto at = xml.find(forger_ca, xml.find(key));
  if (xml.find(key) == std::string::npos || at == std::string::npos) {
    ADD_FAILURE() << "no identity_ca property in " << out;
    return "";
  }
  xml.replace(at, forger_ca.size(), "file://" + Security::lab() + "/ca/ca.pem");
  std::ofstream(out) << xml;
  return out;
}

TEST_F(Security, RoguesCannotMoveTheHand) {
  // A second lab: its own CA, and a "mapper" whose certificate that CA signed.
  const std::string foreign = make_lab("foreign", "someone else", "mapper");
  ASSERT_FALSE(HasFatalFailure()) << "making the foreign lab's certificates failed";
  const std::string forged_qos = forge_glove_permissions();
  ASSERT_FALSE(HasFatalFailure()) << "forging the glove's permissions failed";
  TestDomain domain;
  dds::Participant observer({domain.id(), qos("monitor"), "security-test"});
  HandStates states;
  dds::Reader<HandStatePubSubType> reader(observer, dds::kHandState,
                                          [&](const HandState& s, const dds::SampleMeta&) {
                                            states.add(s.header().origin_stamp_ns());
                                          });
  Process sim("teleop-hand-sim", {"--domain", domain.str()});
  Process server("teleop-hand-server", {"--domain", domain.str(), "--qos", qos("hand-server")});
  ASSERT_TRUE(eventually([&] { return reader.matched() >= 1; }, 20s)) << server.stderr_text();

  // Each commander marks its commands with its own origin range.
  constexpr std::int64_t kForeignCa = 1'000'000'000'000, kUnsecured = 2'000'000'000'000,
                         kNoPermission = 3'000'000'000'000, kMapper = 4'000'000'000'000,
                         kForged = 5'000'000'000'000;
  const auto commander = [&](const std::string& qos_file, std::int64_t origin,
                             std::vector<std::string> extra) {
    std::vector<std::string> args{"--domain", domain.str(),           "--qos",    qos_file,
                                  "--origin", std::to_string(origin), "--source", "rogue"};
    args.insert(args.end(), extra.begin(), extra.end());
    return std::make_unique<Process>(TELEOP_TEST_COMMANDER, args);
  };
  // The rogues publish for 6 s, past the time the legitimate one needs to be matched.
  auto foreign_ca = commander(foreign + "/qos/mapper.xml", kForeignCa, {"--duration", "6"});
  auto unsecured = commander(udp_only(), kUnsecured, {"--duration", "6"});
  auto no_permission = commander(qos("glove"), kNoPermission, {"--duration", "6"});
  auto forged = commander(forged_qos, kForged, {"--duration", "6"});
  // Positive control: the same program with the mapper's identity moves the hand.
  auto mapper = commander(qos("mapper"), kMapper, {"--duration", "3", "--wait-readers", "1"});

  EXPECT_EQ(mapper->wait(30s), 0) << mapper->stderr_text();
  EXPECT_EQ(foreign_ca->wait(30s), 0) << foreign_ca->stderr_text();
  EXPECT_EQ(unsecured->wait(30s), 0) << unsecured->stderr_text();
  // Its own forged permissions let the glove's identity make the writer on its host...
  EXPECT_EQ(forged->wait(30s), 0) << forged->stderr_text();
  // Access control refuses the glove's identity a hand command writer on its own host.
  EXPECT_EQ(no_permission->wait(30s), 1) << no_permission->stderr_text();
  EXPECT_NE(
      no_permission->stderr_text().find("cannot create the DataWriter of teleop/hand/command"),
      std::string::npos)
      << no_permission->stderr_text();
  EXPECT_TRUE(wait_until([&] { return states.from(kMapper) >= 100; }, 5s,
                         "100 hand states of the mapper identity's commands"));
  EXPECT_EQ(server.stop(3s), 0) << server.stderr_text();
  EXPECT_EQ(sim.stop(3s), 0) << sim.stderr_text();

  EXPECT_GE(states.from(kMapper), 100u) << "the positive control: the mapper's identity must "
                                           "move the hand (300 commands sent)";
  EXPECT_EQ(states.from(kForeignCa), 0u) << "the hand applied commands of another CA's identity";
  EXPECT_EQ(states.from(kUnsecured), 0u) << "the hand applied commands of an unsecured participant";
  EXPECT_EQ(states.from(kNoPermission), 0u) << "the hand applied commands of an identity "
                                               "without permission";
  // ... but the hand server checks them against the lab's CA.
  EXPECT_EQ(states.from(kForged), 0u) << "the hand applied commands of an identity with "
                                         "permissions signed by another CA";
  // Nobody matched the rogues' writers.
  EXPECT_NE(foreign_ca->stdout_text().find(", 0 readers matched"), std::string::npos)
      << foreign_ca->stdout_text();
  EXPECT_NE(unsecured->stdout_text().find(", 0 readers matched"), std::string::npos)
      << unsecured->stdout_text();
  EXPECT_NE(forged->stdout_text().find(", 0 readers matched"), std::string::npos)
      << forged->stdout_text();
}

/// secure_qos.py on `base` for the lab's mapper, with `extra` options: its exit code, the
/// file it wrote (empty when none) and its stderr.
struct Secured {
  int code = -1;
  std::string xml, err;
};
Secured secure_qos(const std::string& base, std::vector<std::string> extra = {}) {
  const std::string out = temp_path("secured-" + std::to_string(std::rand()) + ".xml");
  std::vector<std::string> args{source_dir() + "/deploy/security/secure_qos.py",
                                "--dir", Security::lab(), "--identity", "mapper",
                                "--base", base, "--out", out};
  args.insert(args.end(), extra.begin(), extra.end());
  Process p("/usr/bin/python3", args);
  const auto code = p.wait(30s);
  return {code.value_or(-1), slurp(out), p.stderr_text()};
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST_F(Security, AMulticastBaseIsSecuredWithUnicastDiscoveryToThisHostAndThePeer) {
  // Fast DDS 2.9 sometimes never starts the handshake with a peer whose announcement reaches
  // it by multicast and unicast at once; secured copies of a multicast base discover by
  // unicast (docs/security.md, "Discovery").
  const std::string qos = source_dir() + "/config/qos/";
  const Secured local = secure_qos(qos + "default.xml");
  ASSERT_EQ(local.code, 0) << local.err;
  EXPECT_EQ(count(local.xml, "<metatrafficUnicastLocatorList>"), 1u) << local.xml;
  EXPECT_EQ(count(local.xml, "<initialPeersList>"), 1u) << local.xml;
  EXPECT_EQ(count(local.xml, "<address>127.0.0.1</address>"), 1u) << local.xml;
  EXPECT_EQ(count(local.xml, "<maxInitialPeersRange>10</maxInitialPeersRange>"), 1u);
  EXPECT_EQ(count(local.xml, "dds.sec.auth.plugin"), 1u);

  const Secured two = secure_qos(qos + "lan_multicast.xml", {"--need-peer", "--peer", "10.1.2.3"});
  ASSERT_EQ(two.code, 0) << two.err;
  EXPECT_EQ(count(two.xml, "<address>127.0.0.1</address>"), 1u) << two.xml;
  EXPECT_EQ(count(two.xml, "<address>10.1.2.3</address>"), 1u) << two.xml;

  // Two hosts without the other's address: refused, naming the way out.
  const Secured alone = secure_qos(qos + "lan_multicast.xml", {"--need-peer"});
  EXPECT_EQ(alone.code, 1);
  EXPECT_TRUE(alone.xml.empty());
  EXPECT_NE(alone.err.find("lan_multicast.xml discovers by multicast"), std::string::npos)
      << alone.err;
  EXPECT_NE(alone.err.find("--peer ADDR"), std::string::npos) << alone.err;
  const Secured named = secure_qos(qos + "default.xml", {"--peer", "robot.local"});
  EXPECT_EQ(named.code, 1);
  EXPECT_NE(named.err.find("--peer 'robot.local': expected an IPv4 address"), std::string::npos)
      << named.err;
  const Secured group = secure_qos(qos + "default.xml", {"--peer", "239.255.0.1"});
  EXPECT_EQ(group.code, 1);
  EXPECT_NE(group.err.find("not a multicast"), std::string::npos) << group.err;
  // Without --peer and without --local: converted for this host, and said so.
  EXPECT_NE(local.err.find("on this host only (127.0.0.1)"), std::string::npos) << local.err;
  const Secured demo = secure_qos(qos + "default.xml", {"--local"});
  ASSERT_EQ(demo.code, 0) << demo.err;
  EXPECT_EQ(demo.err, "");

  // The robot's role, secured on its multicast default without --peer, refuses to start.
  TestDomain domain;
  Process robot(source_dir() + "/deploy/robot.sh",
                {"--build-dir", std::string(TELEOP_BIN_DIR) + "/..", "--domain", domain.str(),
                 "--duration", "2", "--log-dir", temp_path("robot-log"), "--secure", lab()});
  const auto code = robot.wait(60s);
  ASSERT_TRUE(code.has_value()) << "the robot role started anyway";
  EXPECT_EQ(*code, 2) << robot.stderr_text();
  EXPECT_NE(robot.stderr_text().find("discovers by multicast"), std::string::npos)
      << robot.stderr_text();
  EXPECT_NE(robot.stderr_text().find("(--peer ADDR)"), std::string::npos);

  // Bases with discovery of their own are left as they are: unicast peers (filled), a
  // discovery server, shared memory.
  for (const char* file : {"unicast_peers.xml", "discovery_server.xml", "shm_only.xml"}) {
    SCOPED_TRACE(file);
    std::string text = slurp(qos + file);
    for (const auto& [placeholder, value] :
         {std::pair<std::string, std::string>{"@TELEOP_PEER@", "10.1.2.3"},
          {"@TELEOP_DISCOVERY_ADDR@", "10.1.2.3"},
          {"@TELEOP_DISCOVERY_PORT@", "11811"}}) {
      for (auto at = text.find(placeholder); at != std::string::npos; at = text.find(placeholder))
        text.replace(at, placeholder.size(), value);
    }
    const std::string filled = temp_path(std::string("filled-") + file);
    std::ofstream(filled) << text;
    const Secured kept = secure_qos(filled, {"--need-peer"});
    ASSERT_EQ(kept.code, 0) << kept.err;
    EXPECT_EQ(count(kept.xml, "Secured: discovery by unicast"), 0u) << kept.xml;
    EXPECT_EQ(count(kept.xml, "<metatrafficUnicastLocatorList>"),
              count(text, "<metatrafficUnicastLocatorList>"));
    EXPECT_EQ(count(kept.xml, "<initialPeersList>"), count(text, "<initialPeersList>"));
  }
}

TEST_F(Security, DemoRunsSecuredAndSaysSo) {
  TestDomain domain;
  const std::string report = temp_path("report.json");
  const std::string certs = temp_path("demo-security");  // made by the demo: it is absent
  Process demo(
      source_dir() + "/deploy/demo.sh",
      {"--no-setup", "--no-build", "--build-dir", std::string(TELEOP_BIN_DIR) + "/..", "--duration",
       "5", "--domain", domain.str(), "--report", report, "--secure", "--security-dir", certs});
  const auto code = demo.wait(90s);
  ASSERT_TRUE(code.has_value()) << "the demo did not finish";
  ASSERT_EQ(*code, 0) << demo.stdout_text() << demo.stderr_text();
  EXPECT_NE(demo.stdout_text().find("secured: true (auth=builtin.PKI-DH"), std::string::npos)
      << demo.stdout_text();
  std::ifstream in(report);
  ASSERT_TRUE(in) << "no report at " << report;
  const nlohmann::json r = nlohmann::json::parse(in);
  EXPECT_TRUE(r["secured"].get<bool>());
  for (const auto& t : r["topics"]) {
    EXPECT_GT(t["samples"].get<std::uint64_t>(), 50u) << t["topic"];
  }
}

}  // namespace
}  // namespace teleop::testing
