// teleop-monitor --http (docs/webview.md) on a short real pipeline (hand-sim, hand-server,
// mapper, glove): /snapshot changes and matches the pipeline (latency histograms, status
// timelines), /events streams snapshots, anything but GET is 405, an unknown path 404, a
// ninth event stream 503, and an address that is not this host's is refused; /model is the
// arm --arm-model names, and the snapshot carries the arm server's joints, flange and target.
// Attackers (huge headers, clients that trickle their requests or never read their answers)
// neither grow the monitor nor starve its answers nor touch the control path.

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cerrno>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "support/process.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

/// A TCP connection to 127.0.0.1:port (closed when destroyed).
class Connection {
 public:
  explicit Connection(int port) : fd_(socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0)) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ok_ = fd_ >= 0 && connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0;
  }
  ~Connection() {
    if (fd_ >= 0) close(fd_);
  }
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  bool send_request(const std::string& method, const std::string& path,
                    const std::string& host = "127.0.0.1") {
    const std::string r = method + " " + path + " HTTP/1.1\r\nHost: " + host +
                          "\r\nConnection: close\r\nContent-Length: 0\r\n\r\n";
    return ok_ && write(fd_, r.data(), r.size()) == static_cast<ssize_t>(r.size());
  }
  /// Reads until `done(received)` holds, the peer closes, or `timeout` passes.
  template <typename Done>
  std::string read_until(Done done, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + scaled(timeout);
    while (!done(received_) && std::chrono::steady_clock::now() < end) {
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, 50) <= 0) continue;
      char buf[4096];
      const ssize_t n = read(fd_, buf, sizeof(buf));
      if (n <= 0) break;
      received_.append(buf, static_cast<std::size_t>(n));
    }
    return received_;
  }

 private:
  int fd_;
  bool ok_ = false;
  std::string received_;
};

struct Response {
  int status = 0;
  std::string headers, body;
};

Response request(int port, const std::string& method, const std::string& path,
                 const std::string& host = "127.0.0.1") {
  Connection c(port);
  Response r;
  if (!c.send_request(method, path, host)) return r;
  const std::string all = c.read_until([](const std::string&) { return false; }, 5s);
  const auto split = all.find("\r\n\r\n");
  if (all.rfind("HTTP/1.1 ", 0) != 0 || split == std::string::npos) return r;
  r.status = std::stoi(all.substr(9, 3));
  r.headers = all.substr(0, split);
  r.body = all.substr(split + 4);
  return r;
}

nlohmann::json snapshot(int port) {
  const Response r = request(port, "GET", "/snapshot");
  EXPECT_EQ(r.status, 200) << r.headers;
  EXPECT_NE(r.headers.find("application/json"), std::string::npos) << r.headers;
  return nlohmann::json::parse(r.body, nullptr, false);
}

const nlohmann::json& topic(const nlohmann::json& s, const std::string& name) {
  for (const auto& t : s["topics"]) {
    if (t["topic"] == name) return t;
  }
  static const nlohmann::json none;
  ADD_FAILURE() << "no topic " << name << " in " << s.dump();
  return none;
}

/// The port teleop-monitor logs ("web view on http://127.0.0.1:PORT/"), or 0.
int logged_port(const Process& monitor) {
  std::smatch m;
  const std::string err = monitor.stderr_text();
  static const std::regex kLine("web view on http://127\\.0\\.0\\.1:([0-9]+)/");
  return std::regex_search(err, m, kLine) ? std::stoi(m[1]) : 0;
}

/// `count` finite joints in [lo, hi] (the SAH: 13 in rad; the ADAPT: 12 motors in 0..1).
void expect_joints(const nlohmann::json& joints, const char* what, std::size_t count = 13,
                   double lo = -3.2, double hi = 3.2) {
  ASSERT_EQ(joints.size(), count) << what;
  for (const auto& j : joints) {
    ASSERT_TRUE(j.is_number()) << what << ": " << joints.dump();
    const double v = j.get<double>();
    EXPECT_TRUE(std::isfinite(v)) << what;
    EXPECT_GE(v, lo) << what;
    EXPECT_LE(v, hi) << what;
  }
}

/// The hand command's recognition as the snapshot shows it: paper 1's grasp types with
/// nine memberships in [0, 1], or paper 2's gestures with a progress in [0, 1] and none.
void expect_recognition(const nlohmann::json& hand) {
  static const std::vector<std::string> kGrasps{"none", "TIe",   "TIf",    "TIMe",   "TIMf",
                                               "TIMRe", "TIMRf", "tripod", "sphere", "disk"};
  static const std::vector<std::string> kGestures{"none", "power", "semi-power", "precision"};
  const bool gesture = hand["mode"] == "gesture";
  const auto& names = gesture ? kGestures : kGrasps;
  const int gt = hand["grasp_type"].get<int>();
  ASSERT_GE(gt, 0);
  ASSERT_LT(gt, static_cast<int>(names.size()));
  EXPECT_EQ(hand["grasp_name"], names[static_cast<std::size_t>(gt)]) << hand.dump();
  if (!hand["progress"].is_null()) {
    EXPECT_GE(hand["progress"].get<double>(), 0.0);
    EXPECT_LE(hand["progress"].get<double>(), 1.0);
  }
  if (hand["memberships"].is_null()) return;
  EXPECT_FALSE(gesture) << "paper 2 computes no memberships";
  ASSERT_EQ(hand["memberships"].size(), 9u);
  for (const auto& a : hand["memberships"]) {
    EXPECT_GE(a.get<double>(), 0.0);
    EXPECT_LE(a.get<double>(), 1.0);
  }
}

TEST(WebView, SnapshotAndEventsFollowTheRunningPipeline) {
  TestDomain domain;
  const std::vector<std::string> common{"--domain", domain.str()};
  const auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.end(), common.begin(), common.end());
    return extra;
  };
  Process sim("teleop-hand-sim", with({}));
  Process server("teleop-hand-server", with({}));
  Process mapper("teleop-mapper", with({}));
  Process monitor("teleop-monitor", with({"--http", "0"}));
  int port = 0;
  ASSERT_TRUE(eventually([&] { return (port = logged_port(monitor)) > 0; }, 10s))
      << monitor.stderr_text();
  Process glove("teleop-glove", with({"--rate", "100", "--duration", "15"}));

  ASSERT_TRUE(eventually(
      [&] {
        const nlohmann::json s = snapshot(port);
        return s.is_object() && s["servers"]["hand"]["status"] == "OK" &&
               topic(s, "teleop/hand/state")["samples"].get<std::uint64_t>() > 50;
      },
      15s))
      << snapshot(port).dump();
  const nlohmann::json a = snapshot(port);
  ASSERT_TRUE(a.is_object());
  // A later snapshot, at least 1.2 s on, in which every topic has grown by more than 30
  // samples (a loaded machine may take longer to get there than 1.2 s).
  nlohmann::json b;
  const auto grown = [&](const nlohmann::json& s) {
    if (!s.is_object() || s["time_ns"].get<std::int64_t>() < a["time_ns"].get<std::int64_t>() +
                                                                   1'200'000'000)
      return false;
    for (const char* t : {"teleop/glove", "teleop/hand/command", "teleop/hand/state"}) {
      if (topic(s, t)["samples"].get<std::uint64_t>() <=
          topic(a, t)["samples"].get<std::uint64_t>() + 30)
        return false;
    }
    return true;
  };
  ASSERT_TRUE(eventually([&] { return grown(b = snapshot(port)); }, 10s))
      << "before: " << a.dump() << "\nlatest: " << b.dump();

  // Values change, and as the pipeline makes them.
  EXPECT_GT(b["time_ns"].get<std::int64_t>(), a["time_ns"].get<std::int64_t>());
  EXPECT_EQ(b["domain"], domain.id());
  EXPECT_EQ(b["secured"], false);
  for (const char* t : {"teleop/glove", "teleop/hand/command", "teleop/hand/state"}) {
    SCOPED_TRACE(t);
    // The last whole second's rate: live, and no more than the 100 Hz glove makes (with
    // room for a second's edges). How near 100 Hz is the machine's load, not the view's.
    const double rate = topic(b, t)["rate_hz"].get<double>();
    EXPECT_GT(rate, 0.0);
    EXPECT_LT(rate, 200.0);
    EXPECT_EQ(topic(b, t)["lost"].get<std::uint64_t>(), 0u);
  }
  EXPECT_EQ(topic(b, "teleop/arm/state")["samples"].get<std::uint64_t>(), 0u) << "no arm server";
  const auto& state = topic(b, "teleop/hand/state");
  ASSERT_GT(state["latency_count"].get<std::size_t>(), 0u);
  EXPECT_GT(state["latency_p50_ms"].get<double>(), 0.0);
  EXPECT_GE(state["latency_p99_ms"].get<double>(), state["latency_p50_ms"].get<double>());
  const auto& hand = b["servers"]["hand"];
  EXPECT_EQ(hand["status"], "OK");
  EXPECT_GT(hand["since_s"].get<double>(), 0.0);
  EXPECT_LT(hand["last_state_age_s"].get<double>(), 1.0);
  EXPECT_TRUE(b["servers"]["arm"]["status"].is_null());
  EXPECT_EQ(b["hand"]["command_seen"], true);
  EXPECT_EQ(b["hand"]["command_source"].get<std::string>().rfind("mapper@", 0), 0u);
  EXPECT_TRUE(b["hand"]["mode"].is_string());
  expect_joints(b["hand"]["commanded"], "commanded");
  expect_joints(b["hand"]["measured"], "measured");
  expect_recognition(b["hand"]);
  EXPECT_NE(a["hand"]["commanded"], b["hand"]["commanded"]) << "the synthetic operator moves";

  // Latency histograms: 32 counts per topic on the snapshot's 31 edges, adding up to the
  // topic's latency count, and growing with it.
  ASSERT_EQ(b["latency_bin_edges_ms"].size(), 31u);
  for (const auto& t : b["topics"]) {
    SCOPED_TRACE(t["topic"].get<std::string>());
    ASSERT_EQ(t["latency_bins"].size(), 32u);
    std::uint64_t sum = 0;
    for (const auto& c : t["latency_bins"]) sum += c.get<std::uint64_t>();
    EXPECT_EQ(sum, t["latency_count"].get<std::uint64_t>());
  }
  const auto binned = [](const nlohmann::json& t) {
    std::uint64_t sum = 0;
    for (const auto& c : t["latency_bins"]) sum += c.get<std::uint64_t>();
    return sum;
  };
  EXPECT_GT(binned(topic(b, "teleop/hand/state")), binned(topic(a, "teleop/hand/state")) + 30);
  // Status timelines: the hand's ends OK now and lies within the window; no arm server, no
  // arm timeline.
  EXPECT_EQ(b["timeline_window_s"].get<double>(), 60.0);
  const auto& tl = hand["timeline"];
  ASSERT_GE(tl.size(), 1u) << hand.dump();
  EXPECT_EQ(tl.back()["status"], "OK");
  EXPECT_GT(tl.back()["to_s"].get<double>(), -1.0);
  EXPECT_LE(tl.back()["to_s"].get<double>(), 0.0);
  EXPECT_GE(tl.front()["from_s"].get<double>(), -60.0);
  EXPECT_LT(tl.front()["from_s"].get<double>(),
            a["servers"]["hand"]["timeline"].front()["from_s"].get<double>() - 1.0)
      << "1.2 s later, the same start lies 1.2 s further back";
  EXPECT_FALSE(b["servers"]["arm"].contains("timeline"));

  // /events: a stream of snapshots at about 20 Hz.
  {
    Connection c(port);
    ASSERT_TRUE(c.send_request("GET", "/events"));
    const auto count = [](const std::string& s) {
      std::size_t n = 0;
      for (auto p = s.find("\ndata: "); p != std::string::npos; p = s.find("\ndata: ", p + 1)) ++n;
      return n;
    };
    const auto t0 = std::chrono::steady_clock::now();
    const std::string text = c.read_until([&](const std::string& s) { return count(s) >= 10; }, 5s);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_GE(count(text), 10u) << text.substr(0, 400);
    EXPECT_NE(text.find("text/event-stream"), std::string::npos);
    EXPECT_GT(s, 0.2) << "10 events at 20 Hz take about 0.5 s";
    // Each event is one whole snapshot, newer than the one before.
    std::int64_t last = 0;
    std::size_t parsed = 0;
    for (auto p = text.find("\ndata: "); p != std::string::npos; p = text.find("\ndata: ", p + 1)) {
      const auto end = text.find("\n\n", p + 1);
      if (end == std::string::npos) break;
      const auto j = nlohmann::json::parse(text.substr(p + 7, end - p - 7), nullptr, false);
      ASSERT_TRUE(j.is_object()) << text.substr(p, 200);
      EXPECT_GT(j["time_ns"].get<std::int64_t>(), last);
      last = j["time_ns"].get<std::int64_t>();
      ++parsed;
    }
    EXPECT_GE(parsed, 9u);
  }

  // Read-only: anything but GET is 405; an unknown path 404; the page and Chart.js served.
  for (const char* method : {"POST", "PUT", "DELETE", "PATCH"}) {
    SCOPED_TRACE(method);
    const Response r = request(port, method, "/snapshot");
    EXPECT_EQ(r.status, 405) << r.headers;
    EXPECT_NE(r.headers.find("Allow: GET"), std::string::npos) << r.headers;
  }
  EXPECT_EQ(request(port, "POST", "/").status, 405);
  EXPECT_EQ(request(port, "GET", "/no-such-page").status, 404);
  EXPECT_EQ(request(port, "GET", "/../etc/passwd").status, 404);
  const Response page = request(port, "GET", "/");
  EXPECT_EQ(page.status, 200);
  EXPECT_NE(page.body.find("<script src=\"/chart.js\">"), std::string::npos);
  const Response chart = request(port, "GET", "/chart.js");
  EXPECT_EQ(chart.status, 200);
  EXPECT_NE(chart.body.find("Chart.js v"), std::string::npos) << "Debian's libjs-chart.js";
  EXPECT_EQ(request(port, "GET", "/app.js").status, 200);
  EXPECT_EQ(request(port, "GET", "/arm3d.js").status, 200);
  const Response three = request(port, "GET", "/three.js");
  EXPECT_EQ(three.status, 200);
  EXPECT_NE(three.body.find("REVISION=\"111\""), std::string::npos) << "Debian's libjs-three";
  EXPECT_NE(page.body.find("<script src=\"/three.js\">"), std::string::npos);
  const auto model = nlohmann::json::parse(request(port, "GET", "/model").body, nullptr, false);
  EXPECT_EQ(model["name"], "fr3") << "the arm server's default";
  EXPECT_EQ(model["dof"], 7);
  // Bound to loopback, it answers to a loopback Host only (DNS rebinding).
  EXPECT_EQ(request(port, "GET", "/snapshot", "localhost:" + std::to_string(port)).status, 200);
  EXPECT_EQ(request(port, "GET", "/snapshot", "127.0.0.1:" + std::to_string(port)).status, 200);
  EXPECT_EQ(request(port, "GET", "/snapshot", "attacker.example:" + std::to_string(port)).status,
            403);
  EXPECT_EQ(request(port, "GET", "/", "attacker.example").status, 403);

  // At most 8 event streams: a ninth is refused with 503, and a closed one makes room.
  {
    std::vector<std::unique_ptr<Connection>> streams;
    // A stream closed above is counted until the server's next write to it fails (a
    // write or two at 20 Hz): open each one until it is accepted.
    for (int i = 0; i < 8; ++i) {
      std::string t;
      ASSERT_TRUE(eventually(
          [&] {
            auto c = std::make_unique<Connection>(port);
            if (!c->send_request("GET", "/events")) return false;
            t = c->read_until(
                [](const std::string& s) { return s.find("\ndata: ") != std::string::npos ||
                                                  s.find("\r\n\r\n503") != std::string::npos; },
                5s);
            if (t.rfind("HTTP/1.1 200", 0) != 0) return false;
            streams.push_back(std::move(c));
            return true;
          },
          3s))
          << "stream " << i << ": " << t.substr(0, 200);
    }
    const Response refused = request(port, "GET", "/events");
    EXPECT_EQ(refused.status, 503) << refused.headers;
    // Eight streams that no longer read: the monitor still counts samples and serves.
    const auto before = topic(snapshot(port), "teleop/hand/state")["samples"].get<std::uint64_t>();
    std::uint64_t after = before;
    EXPECT_TRUE(eventually(
        [&] {
          const nlohmann::json s = snapshot(port);
          if (s.is_object()) after = topic(s, "teleop/hand/state")["samples"].get<std::uint64_t>();
          return after > before + 10;
        },
        10s))
        << "the rest still served, the DDS side unblocked: " << before << " -> " << after;
    streams.pop_back();
    // The server notices the closed stream at its next write (within 50 ms).
    EXPECT_TRUE(eventually(
        [&] {
          Connection c(port);
          c.send_request("GET", "/events");
          return c.read_until([](const std::string& s) { return s.size() >= 12; }, 2s)
                     .rfind("HTTP/1.1 200", 0) == 0;
        },
        5s));
  }

  EXPECT_EQ(glove.wait(25s), 0) << glove.stderr_text();
  EXPECT_EQ(monitor.stop(5s), 0) << monitor.stderr_text();
  EXPECT_EQ(mapper.stop(2s), 0) << mapper.stderr_text();
  EXPECT_EQ(server.stop(2s), 0) << server.stderr_text();
  EXPECT_EQ(sim.stop(2s), 0) << sim.stderr_text();
}

TEST(WebView, ShowsPaperTwosGestureAndProgressOnTheAdaptHand) {
  TestDomain domain;
  const std::vector<std::string> common{"--domain", domain.str()};
  const auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.end(), common.begin(), common.end());
    return extra;
  };
  Process sim("teleop-hand-sim", with({"--hand", "adapt"}));
  Process server("teleop-hand-server", with({"--hand", "adapt"}));
  Process mapper("teleop-mapper", with({"--mapping", "gesture", "--config",
                                        source_dir() + "/config/mapping/adapt_manus.yaml"}));
  Process monitor("teleop-monitor", with({"--http", "0"}));
  int port = 0;
  ASSERT_TRUE(eventually([&] { return (port = logged_port(monitor)) > 0; }, 10s))
      << monitor.stderr_text();
  Process glove("teleop-glove",
                with({"--config", source_dir() + "/config/components/glove_demo.yaml",
                      "--operator", "gesture", "--duration", "8"}));
  // The gesture operator closes the hand in each gesture in turn: a gesture recognised with
  // a progress past one half, at some snapshot.
  nlohmann::json seen;
  ASSERT_TRUE(eventually(
      [&] {
        const nlohmann::json s = snapshot(port);
        if (!s.is_object() || s["servers"]["hand"]["status"] != "OK") return false;
        const auto& h = s["hand"];
        if (h["mode"] != "gesture" || h["grasp_type"].get<int>() == 0 || h["progress"].is_null() ||
            h["progress"].get<double>() < 0.5) {
          return false;
        }
        seen = s;
        return true;
      },
      15s))
      << snapshot(port).dump();
  const auto& h = seen["hand"];
  expect_recognition(h);
  EXPECT_TRUE(h["memberships"].is_null()) << h.dump();
  expect_joints(h["commanded"], "commanded motors", 12, 0.0, 1.0);
  expect_joints(h["measured"], "measured motors", 12, 0.0, 1.0);
  EXPECT_EQ(seen["recognition_modes"].size(), 1u) << seen["recognition_modes"];
  EXPECT_EQ(glove.wait(20s), 0) << glove.stderr_text();
  EXPECT_EQ(monitor.stop(5s), 0) << monitor.stderr_text();
  EXPECT_EQ(mapper.stop(2s), 0) << mapper.stderr_text();
  EXPECT_EQ(server.stop(2s), 0) << server.stderr_text();
  EXPECT_EQ(sim.stop(2s), 0) << sim.stderr_text();
}

TEST(WebView, TheDemoServesItOnThePortItPrints) {
  TestDomain domain;
  // A port free now (bound, then released), which the demo's monitor takes.
  int port = 0;
  {
    const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof(a);
    ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)), 0);
    getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    port = ntohs(a.sin_port);
    close(fd);
  }
  Process demo(
      source_dir() + "/deploy/demo.sh",
      {"--no-setup", "--no-build", "--build-dir", std::string(TELEOP_BIN_DIR) + "/..", "--duration",
       "5", "--domain", domain.str(), "--http", std::to_string(port), "--arm", "tx90"});
  const std::string url = "demo: live view on http://127.0.0.1:" + std::to_string(port) + "/";
  ASSERT_TRUE(eventually([&] { return demo.stdout_text().find(url) != std::string::npos; }, 20s))
      << demo.stdout_text() << demo.stderr_text();
  // Once the operator runs, the page's snapshot counts the glove's samples.
  ASSERT_TRUE(eventually([&] {
    const Response r = request(port, "GET", "/snapshot");
    if (r.status != 200) return false;
    const nlohmann::json j = nlohmann::json::parse(r.body, nullptr, false);
    if (!j.is_object() || !j.contains("topics")) return false;
    for (const auto& t : j["topics"]) {
      if (t["topic"] == "teleop/glove" && t["samples"].get<std::uint64_t>() > 50) return true;
    }
    return false;
  }, 20s)) << demo.stdout_text();
  // The page draws the arm the demo's arm server runs: --arm tx90's file.
  const auto model = nlohmann::json::parse(request(port, "GET", "/model").body, nullptr, false);
  EXPECT_EQ(model["name"], "tx90") << model;
  EXPECT_NE(model["source"].get<std::string>().find("config/arm/tx90.yaml"), std::string::npos);
  ASSERT_EQ(demo.wait(60s), 0) << demo.stdout_text() << demo.stderr_text();
  EXPECT_NE(demo.stdout_text().find("demo: OK"), std::string::npos);
}

TEST(WebView, AnAddressNotOfThisHostIsRefused) {
  TestDomain domain;
  // 192.0.2.1 (TEST-NET-1) is on no interface here: binding fails, nothing is sent.
  Process monitor("teleop-monitor",
                  {"--domain", domain.str(), "--http", "0", "--http-bind", "192.0.2.1"});
  const auto code = monitor.wait(10s);
  ASSERT_TRUE(code.has_value()) << "still running";
  EXPECT_EQ(*code, 1) << monitor.stderr_text();
  EXPECT_NE(monitor.stderr_text().find("cannot listen on 192.0.2.1"), std::string::npos)
      << monitor.stderr_text();
}

TEST(WebView, WithoutDebiansChartJsItIsRefusedAtStart) {
  // Hides the file in a private mount namespace (root only): /chart.js is Debian's, never
  // fetched from elsewhere, so the monitor refuses --http without it, having started nothing.
  Process probe("/usr/bin/unshare", {"--mount", "true"});
  if (probe.wait(5s) != 0) GTEST_SKIP() << "no mount namespace here (not root)";
  TestDomain domain;
  Process monitor("/usr/bin/unshare",
                  {"--mount", "sh", "-c",
                   "mount -t tmpfs none /usr/share/javascript/chart.js && exec \"$0\" \"$@\"",
                   bin_dir() + "/teleop-monitor", "--domain", domain.str(), "--http", "0"});
  const auto code = monitor.wait(10s);
  ASSERT_TRUE(code.has_value()) << "still running without Chart.js";
  EXPECT_EQ(*code, 2) << monitor.stderr_text();
  const auto lines = lines_of(monitor.stderr_text());
  ASSERT_EQ(lines.size(), 1u) << monitor.stderr_text();
  EXPECT_NE(lines[0].find("/usr/share/javascript/chart.js/chart.min.js"), std::string::npos);
  EXPECT_NE(lines[0].find("libjs-chart.js"), std::string::npos) << lines[0];
}

TEST(WebView, ServesTheArmModelItIsToldAndTheArmServersStateToDrawIt) {
  TestDomain domain;
  const std::string tx90 = source_dir() + "/config/arm/tx90.yaml";
  Process arm("teleop-arm-server", {"--domain", domain.str(), "--config", tx90});
  Process monitor("teleop-monitor", {"--domain", domain.str(), "--http", "0", "--arm-model", tx90});
  int port = 0;
  ASSERT_TRUE(eventually([&] { return (port = logged_port(monitor)) > 0; }, 10s))
      << monitor.stderr_text();
  const auto model = nlohmann::json::parse(request(port, "GET", "/model").body, nullptr, false);
  ASSERT_TRUE(model.is_object());
  EXPECT_EQ(model["name"], "tx90");
  EXPECT_EQ(model["convention"], "standard");
  EXPECT_EQ(model["dof"], 6);
  EXPECT_EQ(model["source"], tx90);
  EXPECT_EQ(model["joints"][0]["d_m"].get<double>(), 0.478);  // the file's shoulder height
  EXPECT_EQ(model["flange"].size(), 16u);
  // The idle arm server's states: six joints, the flange it computed, the target (its own
  // pose before any command), a NO_COMMAND timeline.
  nlohmann::json s;
  ASSERT_TRUE(eventually(
      [&] {
        s = snapshot(port);
        return s.is_object() && s["arm"].contains("ee_pose") &&
               s["servers"]["arm"]["status"] == "NO_COMMAND";
      },
      15s))
      << s.dump();
  ASSERT_EQ(s["arm"]["joints"].size(), 6u);
  EXPECT_GT(s["arm"]["stamp_ns"].get<std::int64_t>(), 0);
  const auto& p = s["arm"]["ee_pose"]["position"];
  ASSERT_EQ(p.size(), 3u);
  // Home: the forearm level, the flange pointing down at (0.475, 0.05, 0.803) m.
  EXPECT_NEAR(p[0].get<double>(), 0.475, 1e-6);
  EXPECT_NEAR(p[1].get<double>(), 0.05, 1e-6);
  EXPECT_NEAR(p[2].get<double>(), 0.803, 1e-6);
  EXPECT_EQ(s["arm"]["ee_pose"]["orientation"].size(), 4u);
  EXPECT_EQ(s["arm"]["target"]["position"], s["arm"]["ee_pose"]["position"]);
  ASSERT_GE(s["servers"]["arm"]["timeline"].size(), 1u);
  EXPECT_EQ(s["servers"]["arm"]["timeline"].back()["status"], "NO_COMMAND");
  EXPECT_EQ(monitor.stop(5s), 0) << monitor.stderr_text();
  EXPECT_EQ(arm.stop(2s), 0) << arm.stderr_text();

  // By name: the built-in models.
  Process named("teleop-monitor", {"--domain", domain.str(), "--http", "0", "--arm-model", "tx90",
                                   "--duration", "30"});
  ASSERT_TRUE(eventually([&] { return (port = logged_port(named)) > 0; }, 10s))
      << named.stderr_text();
  const auto builtin = nlohmann::json::parse(request(port, "GET", "/model").body, nullptr, false);
  EXPECT_EQ(builtin["name"], "tx90");
  EXPECT_EQ(builtin["joints"], model["joints"]) << "config/arm/tx90.yaml equals the built-in";
  EXPECT_EQ(named.stop(5s), 0) << named.stderr_text();
}

std::size_t open_fds(pid_t pid) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e :
       std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/fd"))
    ++n;
  return n;
}

/// Connections waiting in the accept queue of the listening TCP socket on `port` (IPv4 and
/// IPv6): what a server has not taken yet.
std::size_t accept_queue(int port) {
  std::size_t n = 0;
  for (const char* table : {"/proc/net/tcp", "/proc/net/tcp6"}) {
    std::ifstream in(table);
    std::string line;
    std::getline(in, line);  // the titles
    char local[64], state[8];
    unsigned long tx = 0, rx = 0;
    while (std::getline(in, line)) {
      if (std::sscanf(line.c_str(), "%*s %63s %*s %7s %lx:%lx", local, state, &tx, &rx) != 4)
        continue;
      const char* colon = std::strrchr(local, ':');
      if (colon != nullptr && std::strtol(colon + 1, nullptr, 16) == port &&
          std::string(state) == "0A")
        n += rx;
    }
  }
  return n;
}

TEST(WebView, AFloodOfIdleConnectionsTakesNoMoreDescriptorsThanTheServerHasPlaces) {
  TestDomain domain;
  const std::string report = temp_path("report.json");
  Process monitor("teleop-monitor",
                  {"--domain", domain.str(), "--http", "0", "--report", report, "--duration", "40"});
  int port = 0;
  ASSERT_TRUE(eventually([&] { return (port = logged_port(monitor)) > 0; }, 10s))
      << monitor.stderr_text();
  ASSERT_EQ(request(port, "GET", "/snapshot").status, 200);
  const std::size_t before = open_fds(monitor.pid());

  // 400 connections that send nothing: each accepted one would hold a descriptor in the
  // monitor until its 5 s request deadline.
  std::vector<int> flood;
  for (int i = 0; i < 400; ++i) {
    const int fd = socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    ASSERT_GE(fd, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a));  // EINPROGRESS: not waited for
    flood.push_back(fd);
  }
  // The flood is in: every connection's handshake done (or refused: a SYN the full backlog
  // dropped is sent again after 1 s) and none left in the accept queue for the server to take.
  const auto settled = [&] {
    std::vector<pollfd> p;
    for (int fd : flood) p.push_back({fd, POLLOUT, 0});
    if (poll(p.data(), p.size(), 0) < 0) return false;
    for (const pollfd& e : p) {
      if ((e.revents & (POLLOUT | POLLERR | POLLHUP)) == 0) return false;
    }
    return accept_queue(port) == 0;
  };
  ASSERT_TRUE(wait_until(settled, 10s, "the 400 connections made and taken by the server"));
  const std::size_t during = open_fds(monitor.pid());
  // 44 places (8 event streams and 36 others; each new connection beyond them closes the
  // oldest that is still sending its request), one being accepted, and 4 to spare.
  EXPECT_LE(during, before + 8 + 36 + 1 + 4) << "before the flood: " << before;
  EXPECT_GE(during, before + 12) << "the flood did not reach the server";
  for (int fd : flood) close(fd);

  // Once the flood is gone the backlog drains (each closed connection reads as ended) and
  // the view answers again; the run ends as usual, its report written.
  EXPECT_TRUE(eventually([&] { return request(port, "GET", "/snapshot").status == 200; }, 20s));
  EXPECT_EQ(monitor.stop(10s), 0) << monitor.stderr_text();
  EXPECT_TRUE(nlohmann::json::parse(slurp(report), nullptr, false).is_object()) << report;
}

TEST(WebView, WithoutDebiansThreeJsItIsRefusedAtStart) {
  Process probe("/usr/bin/unshare", {"--mount", "true"});
  if (probe.wait(5s) != 0) GTEST_SKIP() << "no mount namespace here (not root)";
  TestDomain domain;
  Process monitor("/usr/bin/unshare",
                  {"--mount", "sh", "-c",
                   "mount -t tmpfs none /usr/share/javascript/three && exec \"$0\" \"$@\"",
                   bin_dir() + "/teleop-monitor", "--domain", domain.str(), "--http", "0"});
  const auto code = monitor.wait(10s);
  ASSERT_TRUE(code.has_value()) << "still running without three.js";
  EXPECT_EQ(*code, 2) << monitor.stderr_text();
  const auto lines = lines_of(monitor.stderr_text());
  ASSERT_EQ(lines.size(), 1u) << monitor.stderr_text();
  EXPECT_NE(lines[0].find("/usr/share/javascript/three/three.min.js"), std::string::npos);
  EXPECT_NE(lines[0].find("libjs-three"), std::string::npos) << lines[0];
}

TEST(WebView, OptionsAreChecked) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--http", "70000"},
        {"--http", "-1"},
        {"--http-bind", "::1"},
        {"--arm-model", "fr3"},
        {"--http", "0", "--arm-model", "/nonexistent/arm.yaml"},
        {"--http", "0", "--arm-model", "ur5"},
        {"--trace", "/nonexistent/dir/trace.csv"}}) {
    Process monitor("teleop-monitor", args);
    const auto code = monitor.wait(10s);
    ASSERT_TRUE(code.has_value());
    EXPECT_EQ(*code, 2) << monitor.stderr_text();
    EXPECT_EQ(lines_of(monitor.stderr_text()).size(), 1u) << monitor.stderr_text();
  }
}

/// A line of /proc/PID/status in KiB ("VmRSS", "VmHWM": the resident set now, its peak).
std::size_t status_kib(pid_t pid, const std::string& key) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key + ":", 0) == 0) return std::stoul(line.substr(key.size() + 1));
  }
  return 0;
}

/// A blocking TCP connection to 127.0.0.1:port with a small receive buffer (a client that
/// reads slowly or not at all); its sends and reads give up after 10 s.
int raw_connect(int port, int rcvbuf = 0) {
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return fd;
  if (rcvbuf > 0) setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof(rcvbuf));
  const timeval tv{10, 0};
  setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof(tv));
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  // Connects without blocking, waiting 2 s at most: a server that accepts no more leaves
  // the attempt in its backlog, or drops it.
  const int flags = fcntl(fd, F_GETFL);
  fcntl(fd, F_SETFL, flags | O_NONBLOCK);
  int error = 0;
  socklen_t len = sizeof(error);
  pollfd p{fd, POLLOUT, 0};
  if ((connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0 && errno != EINPROGRESS) ||
      (poll(&p, 1, 2000) != 1) || getsockopt(fd, SOL_SOCKET, SO_ERROR, &error, &len) != 0 ||
      error != 0) {
    close(fd);
    return -1;
  }
  fcntl(fd, F_SETFL, flags);
  return fd;
}

/// Whether the server has closed `fd` (a read gives 0 or an error other than EAGAIN).
bool closed_by_server(int fd) {
  char buf[4096];
  for (;;) {
    const ssize_t n = recv(fd, buf, sizeof(buf), MSG_DONTWAIT);
    if (n > 0) continue;  // a response (say, 408 or 431) before the close
    return n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK);
  }
}

/// GET /snapshot's answer times (ms) while `attack` runs in the background, until `done()`
/// holds or `count` answers were timed; an unanswered request counts as the 5 s it waited.
struct Answers {
  std::vector<double> ms;
  int failed = 0;
  double max_ms() const { return ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end()); }
  double median_ms() const {
    if (ms.empty()) return 0.0;
    std::vector<double> s = ms;
    std::nth_element(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(s.size() / 2), s.end());
    return s[s.size() / 2];
  }
};
Answers time_snapshots(int port, std::size_t count, std::chrono::seconds budget = 20s) {
  Answers a;
  const auto end = std::chrono::steady_clock::now() + budget;
  for (std::size_t i = 0; i < count && std::chrono::steady_clock::now() < end; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const Response r = request(port, "GET", "/snapshot");
    a.ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                       .count());
    if (r.status != 200) ++a.failed;
  }
  return a;
}

/// Samples a process's resident set every 5 ms while alive; the peak it saw (KiB).
class RssSampler {
 public:
  explicit RssSampler(pid_t pid) : thread_([this, pid] {
      std::unique_lock lock(mutex_);
      while (!stop_) {
        lock.unlock();
        peak_ = std::max(peak_.load(), status_kib(pid, "VmRSS"));
        lock.lock();
        wake_.wait_for(lock, std::chrono::milliseconds(5), [this] { return stop_; });
      }
    }) {}
  ~RssSampler() { finish(); }
  RssSampler(const RssSampler&) = delete;
  RssSampler& operator=(const RssSampler&) = delete;
  std::size_t finish() {
    {
      const std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
    return peak_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::atomic<std::size_t> peak_{0};
  std::thread thread_;
};

/// `clients` parallel requests, each sending a header of `bytes` (one line) until the
/// server refuses it; returns how many the server answered or closed before all was sent.
int send_huge_headers(int port, int clients, std::size_t bytes) {
  std::atomic<int> cut{0};
  std::vector<std::thread> threads;
  for (int i = 0; i < clients; ++i) {
    threads.emplace_back([&] {
      const int fd = raw_connect(port);
      if (fd < 0) return;
      std::string chunk = "GET /snapshot HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Big: ";
      std::size_t sent = 0;
      bool refused = false;
      while (sent < bytes) {
        const ssize_t n = send(fd, chunk.data(), chunk.size(), MSG_NOSIGNAL);
        if (n <= 0) {
          refused = true;
          break;
        }
        sent += static_cast<std::size_t>(n);
        chunk.assign(64 * 1024, 'a');
      }
      if (!refused) refused = send(fd, "\r\n\r\n", 4, MSG_NOSIGNAL) <= 0;
      char buf[256];
      const ssize_t n = recv(fd, buf, sizeof(buf), 0);  // the answer (a 4xx), or the close
      if (refused || n <= 0 || std::string(buf, static_cast<std::size_t>(n)).find(" 200 ") ==
                                   std::string::npos)
        ++cut;
      close(fd);
    });
  }
  for (auto& t : threads) t.join();
  return cut;
}

// The outside tester's attacks on a monitor beside a running pipeline: huge headers,
// clients that send their headers a line every 0.5 s, clients that never read their answer.
// The monitor's memory stays bounded, /snapshot keeps answering, and the control path keeps
// its rate with nothing lost. Prints the figures (resident set, answer times); the bounds
// are generous: the point is that the server neither grows with an attacker's bytes nor
// waits on one.
TEST(WebView, AttackersNeitherGrowTheMonitorNorStarveItsAnswersNorTouchTheControlPath) {
  TestDomain domain;
  const std::vector<std::string> common{"--domain", domain.str()};
  const auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.end(), common.begin(), common.end());
    return extra;
  };
  Process sim("teleop-hand-sim", with({}));
  Process server("teleop-hand-server", with({}));
  Process mapper("teleop-mapper", with({}));
  Process monitor("teleop-monitor", with({"--http", "0"}));
  int port = 0;
  ASSERT_TRUE(eventually([&] { return (port = logged_port(monitor)) > 0; }, 10s))
      << monitor.stderr_text();
  Process glove("teleop-glove", with({"--rate", "100", "--duration", "60"}));
  ASSERT_TRUE(eventually(
      [&] {
        const nlohmann::json s = snapshot(port);
        return s.is_object() && s["servers"]["hand"]["status"] == "OK" &&
               topic(s, "teleop/hand/state")["samples"].get<std::uint64_t>() > 50;
      },
      15s))
      << snapshot(port).dump();
  const nlohmann::json start = snapshot(port);
  const auto start_ns = start["time_ns"].get<std::int64_t>();
  const Answers quiet = time_snapshots(port, 20);
  const std::size_t rss0 = status_kib(monitor.pid(), "VmRSS");
  std::printf("[webview attack] quiet: RSS %zu KiB, peak so far %zu KiB; /snapshot median %.1f ms, "
              "max %.1f ms\n",
              rss0, status_kib(monitor.pid(), "VmHWM"), quiet.median_ms(), quiet.max_ms());
  constexpr std::size_t kMiB = 1024;  // in KiB
  constexpr std::size_t kGrowthBound = 64 * kMiB;

  // 1. Huge headers: 4 of 16 MiB, then 8 of 64 MiB, in parallel, /snapshot timed meanwhile.
  for (const auto& [clients, mib] : {std::pair{4, 16}, std::pair{8, 64}}) {
    SCOPED_TRACE(std::to_string(clients) + " headers of " + std::to_string(mib) + " MiB");
    RssSampler rss(monitor.pid());
    std::atomic<bool> attacking{true};
    std::atomic<int> cut{0};
    std::thread attack([&, clients = clients, mib = mib] {
      cut = send_huge_headers(port, clients, static_cast<std::size_t>(mib) << 20);
      attacking = false;
    });
    Answers during;
    while (attacking || during.ms.empty()) {
      const Answers one = time_snapshots(port, 1);
      during.ms.push_back(one.ms[0]);
      during.failed += one.failed;
    }
    attack.join();
    const std::size_t peak = rss.finish();
    std::printf("[webview attack] %d headers of %d MiB: RSS peak %zu KiB (+%zu), %d of %d "
                "refused or cut short by the server; /snapshot %zu answers, median %.1f ms, max %.1f ms, "
                "%d failed\n",
                clients, mib, peak, peak > rss0 ? peak - rss0 : 0, cut.load(), clients,
                during.ms.size(), during.median_ms(), during.max_ms(), during.failed);
    EXPECT_LT(peak, rss0 + kGrowthBound) << "the monitor grew with an attacker's header";
    EXPECT_EQ(cut.load(), clients) << "the server read whole headers of " << mib << " MiB";
    EXPECT_EQ(during.failed, 0);
  }
  std::size_t after = 0;
  EXPECT_TRUE(eventually([&] { return (after = status_kib(monitor.pid(), "VmRSS")) <
                                      rss0 + 16 * kMiB; }, 10s))
      << "memory not returned: " << after << " KiB against " << rss0 << " KiB before";
  std::printf("[webview attack] after the headers: RSS %zu KiB\n", after);

  // 2. 12 clients (the outside tester's attack: as many as cpp-httplib had threads), then
  // 100, that send a header line every 0.5 s and never end their request: each is closed by
  // its request's deadline (or to make room), and /snapshot answers meanwhile.
  for (const int count : {12, 100}) {
    SCOPED_TRACE(std::to_string(count) + " slow clients");
    std::vector<int> slow;
    int unconnected = 0;
    for (int i = 0; i < count; ++i) {
      const int fd = raw_connect(port);
      if (fd >= 0) slow.push_back(fd);
      else ++unconnected;
    }
    std::mutex m;
    std::condition_variable stop_cv;
    bool stop = false;
    std::atomic<int> lines{0};
    std::thread trickle([&] {
      std::unique_lock lock(m);
      for (int round = 0; !stop; ++round) {
        for (int fd : slow) {
          const std::string line =
              round == 0 ? std::string("GET /snapshot HTTP/1.1\r\nHost: 127.0.0.1\r\n")
                         : "X-Slow-" + std::to_string(round) + ": 1\r\n";
          if (send(fd, line.data(), line.size(), MSG_NOSIGNAL | MSG_DONTWAIT) > 0) ++lines;
        }
        stop_cv.wait_for(lock, 500ms, [&] { return stop; });  // the attack's own pace
      }
    });
    const Answers during = time_snapshots(port, 40);
    std::size_t closed = 0;
    const auto t0 = std::chrono::steady_clock::now();
    const bool all_closed = eventually(
        [&] {
          closed = static_cast<std::size_t>(std::count_if(slow.begin(), slow.end(), closed_by_server));
          return closed == slow.size();
        },
        20s);
    const double closed_after_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    {
      const std::lock_guard lock(m);
      stop = true;
    }
    stop_cv.notify_all();
    trickle.join();
    for (int fd : slow) close(fd);
    std::printf("[webview attack] %d clients sending a header line every 0.5 s (%d not "
                "connected within 2 s, %d lines sent): /snapshot %zu answers, median %.1f ms, "
                "max %.1f ms, %d failed; %zu of %zu closed by the server (%s within %.1f s more)\n",
                count, unconnected, lines.load(), during.ms.size(), during.median_ms(),
                during.max_ms(), during.failed, closed, slow.size(), all_closed ? "all" : "not all",
                closed_after_s);
    EXPECT_EQ(unconnected, 0) << "connections refused while slow clients held the server";
    EXPECT_EQ(during.failed, 0) << "slow clients starved /snapshot";
    EXPECT_LT(during.max_ms(), static_cast<double>(scaled(2000ms).count()));
    EXPECT_TRUE(all_closed) << closed << " of " << count
                            << " slow clients closed: no deadline per request";
  }

  // 3. 60 clients that ask for /three.js (about 600 KB) and never read it.
  {
    std::vector<int> stalled;
    for (int i = 0; i < 60; ++i) {
      const int fd = raw_connect(port, 4096);
      EXPECT_GE(fd, 0) << "connection " << i << " refused";
      if (fd < 0) break;
      const std::string r = "GET /three.js HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
      EXPECT_EQ(send(fd, r.data(), r.size(), MSG_NOSIGNAL), static_cast<ssize_t>(r.size()));
      stalled.push_back(fd);
    }
    RssSampler rss(monitor.pid());
    const Answers during = time_snapshots(port, 40);
    const std::size_t peak = rss.finish();
    for (int fd : stalled) close(fd);
    std::printf("[webview attack] 60 clients not reading /three.js: RSS peak %zu KiB; /snapshot "
                "%zu answers, median %.1f ms, max %.1f ms, %d failed\n",
                peak, during.ms.size(), during.median_ms(), during.max_ms(), during.failed);
    EXPECT_EQ(during.failed, 0) << "slow readers starved /snapshot";
    EXPECT_LT(during.max_ms(), static_cast<double>(scaled(2000ms).count()));
    EXPECT_LT(peak, rss0 + kGrowthBound);
  }

  // The control path never noticed: the hand's commands and states kept their rate, with
  // nothing lost, and the hand stayed OK.
  const nlohmann::json end = snapshot(port);
  ASSERT_TRUE(end.is_object());
  const double span_s = static_cast<double>(end["time_ns"].get<std::int64_t>() - start_ns) * 1e-9;
  for (const char* t : {"teleop/glove", "teleop/hand/command", "teleop/hand/state"}) {
    SCOPED_TRACE(t);
    const auto n = topic(end, t)["samples"].get<std::uint64_t>() -
                   topic(start, t)["samples"].get<std::uint64_t>();
    std::printf("[webview attack] %s: %.1f Hz over the %.1f s of attacks, %llu lost\n", t,
                static_cast<double>(n) / span_s, span_s,
                static_cast<unsigned long long>(topic(end, t)["lost"].get<std::uint64_t>()));
    EXPECT_GT(static_cast<double>(n), span_s * 100 * 0.5) << "100 Hz, within half";
    EXPECT_EQ(topic(end, t)["lost"].get<std::uint64_t>(), 0u);
  }
  std::printf("[webview attack] the hand's status: %s, %d changes during the attacks\n",
              end["servers"]["hand"]["status"].dump().c_str(),
              end["servers"]["hand"]["changes"].get<int>() -
                  start["servers"]["hand"]["changes"].get<int>());
  EXPECT_EQ(glove.stop(5s), 0) << glove.stderr_text();
  EXPECT_EQ(monitor.stop(10s), 0) << monitor.stderr_text();
  EXPECT_EQ(mapper.stop(5s), 0) << mapper.stderr_text();
  EXPECT_EQ(server.stop(5s), 0) << server.stderr_text();
  EXPECT_EQ(sim.stop(5s), 0) << sim.stderr_text();
}

}  // namespace
}  // namespace teleop::testing
