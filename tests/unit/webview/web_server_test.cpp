// teleop::webview::WebServer without DDS: stalled event streams delay neither the snapshot's
// ticker (the owner's side) nor other requests, the stream limit holds and frees up after the
// write timeout, a missing Chart.js or three.js or a taken port are refused at construction,
// and the arm model is served as given.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "teleop/core/error.hpp"
#include "teleop/webview/web_server.hpp"

namespace teleop::webview {
namespace {

using namespace std::chrono_literals;

std::string fake_js(const std::string& what) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("webview-" + what + "-" + std::to_string(getpid()) + ".js");
  std::ofstream(path) << "/* " << what << " stand-in */\n";
  return path.string();
}
std::string fake_chart_js() { return fake_js("chart"); }
std::string fake_three_js() { return fake_js("three"); }

/// A raw client: `GET path`, a tiny receive buffer, and reads only when asked to.
class Client {
 public:
  Client(int port, const std::string& path) : fd_(socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0)) {
    const int small = 4096;
    setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &small, sizeof(small));
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0) return;
    const std::string r =
        "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";
    ok_ = write(fd_, r.data(), r.size()) == static_cast<ssize_t>(r.size());
  }
  ~Client() { close(fd_); }
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;
  bool ok() const { return ok_; }
  /// Reads until `bytes` arrived, the peer closed, or `timeout` passed.
  std::string read_some(std::size_t bytes, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (got_.size() < bytes && std::chrono::steady_clock::now() < end) {
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, 20) <= 0) continue;
      char buf[65536];
      const ssize_t n = read(fd_, buf, sizeof(buf));
      if (n <= 0) break;
      got_.append(buf, static_cast<std::size_t>(n));
    }
    return got_;
  }

 private:
  int fd_;
  bool ok_ = false;
  std::string got_;
};

TEST(WebServer, StalledStreamsDelayNeitherTheTickerNorOtherRequests) {
  std::atomic<int> calls{0};
  const std::string big(256 * 1024, 'x');  // fills a stalled client's socket buffers at once
  WebServer server({.chart_js = fake_chart_js(), .three_js = fake_three_js()}, [&] {
    ++calls;
    return "{\"n\":" + std::to_string(calls.load()) + ",\"pad\":\"" + big + "\"}";
  });
  ASSERT_GT(server.port(), 0);
  std::vector<std::unique_ptr<Client>> stalled;
  for (int i = 0; i < 8; ++i) {
    stalled.push_back(std::make_unique<Client>(server.port(), "/events"));
    ASSERT_TRUE(stalled.back()->ok());
    const std::string head = stalled.back()->read_some(12, 5s);  // accepted, then never read
    ASSERT_EQ(head.rfind("HTTP/1.1 200", 0), 0u) << head.substr(0, 100);
  }
  const int before = calls.load();
  const auto t0 = std::chrono::steady_clock::now();
  // While eight streams are stuck in their writes: a ninth is refused, /snapshot is served
  // whole and at once, and the ticker keeps building snapshots at its rate.
  Client ninth(server.port(), "/events");
  EXPECT_EQ(ninth.read_some(12, 5s).rfind("HTTP/1.1 503", 0), 0u);
  for (int i = 0; i < 3; ++i) {
    Client snap(server.port(), "/snapshot");
    const auto s0 = std::chrono::steady_clock::now();
    const std::string r = snap.read_some(big.size() + 100, 5s);
    EXPECT_LT(std::chrono::steady_clock::now() - s0, 2s);
    EXPECT_EQ(r.rfind("HTTP/1.1 200", 0), 0u);
    EXPECT_GT(r.size(), big.size());
  }
  std::this_thread::sleep_for(1500ms);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(calls.load() - before, static_cast<int>(s * 20 * 0.5)) << "20 Hz, within half";
  // The write timeout (5 s) drops the stalled streams and frees their places.
  bool freed = false;
  for (auto end = std::chrono::steady_clock::now() + 15s;
       !freed && std::chrono::steady_clock::now() < end; std::this_thread::sleep_for(200ms)) {
    Client again(server.port(), "/events");
    freed = again.read_some(12, 2s).rfind("HTTP/1.1 200", 0) == 0;
  }
  EXPECT_TRUE(freed) << "stalled streams never dropped";
}

TEST(WebServer, WithoutChartJsIsRefusedNamingTheFileAndThePackage) {
  try {
    WebServer server({.chart_js = "/nonexistent/chart.min.js", .three_js = fake_three_js()},
                     [] { return std::string("{}"); });
    FAIL() << "constructed without Chart.js";
  } catch (const ResourceError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/chart.min.js"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("libjs-chart.js"), std::string::npos) << e.what();
  }
}

TEST(WebServer, WithoutThreeJsIsRefusedNamingTheFileAndThePackage) {
  try {
    WebServer server({.chart_js = fake_chart_js(), .three_js = "/nonexistent/three.min.js"},
                     [] { return std::string("{}"); });
    FAIL() << "constructed without three.js";
  } catch (const ResourceError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/three.min.js"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("libjs-three"), std::string::npos) << e.what();
  }
}

TEST(WebServer, ServesThreeJsAndTheArmModelAsGiven) {
  const std::string model = R"({"name":"test arm","dof":1})";
  WebServer server({.chart_js = fake_chart_js(), .three_js = fake_three_js(), .model_json = model},
                   [] { return std::string("{}"); });
  Client m(server.port(), "/model");
  const std::string r = m.read_some(1 << 16, 5s);
  EXPECT_EQ(r.rfind("HTTP/1.1 200", 0), 0u) << r;
  EXPECT_NE(r.find("application/json"), std::string::npos) << r;
  EXPECT_EQ(r.substr(r.size() - model.size()), model) << r;
  Client t(server.port(), "/three.js");
  const std::string js = t.read_some(1 << 16, 5s);
  EXPECT_EQ(js.rfind("HTTP/1.1 200", 0), 0u) << js;
  EXPECT_NE(js.find("three stand-in"), std::string::npos) << js;
}

TEST(WebServer, APortInUseIsRefused) {
  WebServer first({.chart_js = fake_chart_js(), .three_js = fake_three_js()},
                  [] { return std::string("{}"); });
  try {
    WebServer second(
        {.port = first.port(), .chart_js = fake_chart_js(), .three_js = fake_three_js()},
        [] { return std::string("{}"); });
    FAIL() << "two servers on port " << first.port();
  } catch (const ResourceError& e) {
    EXPECT_NE(
        std::string(e.what()).find("cannot listen on 127.0.0.1:" + std::to_string(first.port())),
        std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace teleop::webview
