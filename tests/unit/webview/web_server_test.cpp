// teleop::webview::WebServer without DDS: stalled event streams delay neither the snapshot's
// ticker (the owner's side) nor other requests, the stream limit holds and frees up after the
// write timeout, a missing Chart.js or three.js or a taken port are refused at construction,
// and the arm model is served as given. The limits (docs/webview.md): a header or body over
// its cap is refused before it is read, a request must come whole within its deadline, an
// answer be taken within its own, more connections than places keep nobody out, and the Host
// field is checked strictly. Out of descriptors, it says so once and serves the client that
// waited once they are free.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "../../integration/support/wait.hpp"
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
  std::this_thread::sleep_for(1500ms);  // not a wait: 1.5 s more over which the ticker runs
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(calls.load() - before, static_cast<int>(s * 20 * 0.5)) << "20 Hz, within half";
  // The write timeout (5 s) drops the stalled streams and frees their places.
  bool freed = false;
  for (auto end = std::chrono::steady_clock::now() + 15s;
       // Not a fixed wait: the retry period of a loop that ends when a place is free.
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

/// A raw client for the limits: sends what it is given, reads until the server closes.
class Raw {
 public:
  explicit Raw(int port, int rcvbuf = 0) : fd_(socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0)) {
    if (rcvbuf > 0) setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof(rcvbuf));
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ok_ = connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0;
  }
  ~Raw() { close(fd_); }
  Raw(const Raw&) = delete;
  Raw& operator=(const Raw&) = delete;
  bool ok() const { return ok_; }
  /// Sends all of `bytes` unless the server closes first (false then).
  bool send_all(const std::string& bytes) {
    for (std::size_t at = 0; at < bytes.size();) {
      const ssize_t n = ::send(fd_, bytes.data() + at, bytes.size() - at, MSG_NOSIGNAL);
      if (n <= 0) return false;
      at += static_cast<std::size_t>(n);
    }
    return true;
  }
  /// Reads until the server closes or `timeout` passes; true when it closed.
  bool read_to_close(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, 20) <= 0) continue;
      char buf[65536];
      const ssize_t n = read(fd_, buf, sizeof(buf));
      if (n == 0 || (n < 0 && errno != EINTR)) return true;
      if (n > 0) got_.append(buf, static_cast<std::size_t>(n));
    }
    return false;
  }
  /// Reads until one whole answer (head and Content-Length's body) came, the server closed,
  /// or `timeout` passed.
  void read_answer(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (!whole() && std::chrono::steady_clock::now() < end) {
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, 20) <= 0) continue;
      char buf[65536];
      const ssize_t n = read(fd_, buf, sizeof(buf));
      if (n == 0 || (n < 0 && errno != EINTR)) return;
      if (n > 0) got_.append(buf, static_cast<std::size_t>(n));
    }
  }
  /// Whether the server closed by now (reads what came meanwhile).
  bool closed() { return read_to_close(std::chrono::milliseconds(0)) || gone_now(); }
  const std::string& got() const { return got_; }
  /// The status of the answer received, or 0.
  int status() const {
    return got_.rfind("HTTP/1.1 ", 0) == 0 && got_.size() >= 12 ? std::stoi(got_.substr(9, 3)) : 0;
  }

 private:
  bool whole() const {
    const auto head = got_.find("\r\n\r\n");
    if (head == std::string::npos) return false;
    const auto field = got_.find("Content-Length: ");
    if (field == std::string::npos || field > head) return false;
    return got_.size() - head - 4 >= std::stoul(got_.substr(field + 16));
  }
  bool gone_now() {
    char buf[65536];
    for (;;) {
      const ssize_t n = recv(fd_, buf, sizeof(buf), MSG_DONTWAIT);
      if (n > 0) {
        got_.append(buf, static_cast<std::size_t>(n));
        continue;
      }
      return n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK);
    }
  }
  int fd_;
  bool ok_ = false;
  std::string got_;
};

/// The server's side of its connections in ESTABLISHED (/proc/net/tcp: local port `port`).
std::size_t established_at(int port) {
  std::ifstream in("/proc/net/tcp");
  std::string line;
  std::getline(in, line);  // the titles
  std::size_t n = 0;
  char local[64], state[8];
  while (std::getline(in, line)) {
    if (std::sscanf(line.c_str(), "%*s %63s %*s %7s", local, state) != 2) continue;
    const char* colon = std::strchr(local, ':');
    if (colon != nullptr && std::strtol(colon + 1, nullptr, 16) == port &&
        std::string(state) == "01")
      ++n;
  }
  return n;
}

/// One request's answer status (0: none within 5 s).
int status_of(int port, const std::string& request) {
  Raw c(port);
  if (!c.ok() || !c.send_all(request)) return 0;
  c.read_answer(5s);
  return c.status();
}

TEST(WebServer, AHeaderOverItsCapIsRefusedWith431WithoutBeingRead) {
  WebServer server({.chart_js = fake_chart_js(), .three_js = fake_three_js()},
                   [] { return std::string("{}"); });
  // Just over the cap: refused, and the answer arrives (the server drains what the client
  // still sends before it closes).
  const std::string line(kMaxHeaderBytes, 'a');
  EXPECT_EQ(status_of(server.port(),
                      "GET /snapshot HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Big: " + line + "\r\n\r\n"),
            431);
  // Many small fields adding up to more than the cap: the same.
  std::string many = "GET /snapshot HTTP/1.1\r\nHost: 127.0.0.1\r\n";
  for (int i = 0; i < 1000; ++i) many += "X-" + std::to_string(i) + ": 1\r\n";
  EXPECT_EQ(status_of(server.port(), many + "\r\n"), 431);
  // 64 MiB sent as one field: the server closes long before the client is done, having read
  // a few KiB of it (a client blocked in its send sees the close).
  Raw big(server.port());
  ASSERT_TRUE(big.send_all("GET /snapshot HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Big: "));
  const std::string mib(1 << 20, 'a');
  int sent_mib = 0;
  while (sent_mib < 64 && big.send_all(mib)) ++sent_mib;
  EXPECT_LT(sent_mib, 64) << "the server read a 64 MiB header";
  // Under the cap, served.
  EXPECT_EQ(status_of(server.port(), "GET /snapshot HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Ok: " +
                                         std::string(kMaxHeaderBytes / 2, 'a') + "\r\n\r\n"),
            200);
}

TEST(WebServer, ABodyOverItsCapIsRefusedWith413) {
  WebServer server({.chart_js = fake_chart_js(), .three_js = fake_three_js()},
                   [] { return std::string("{}"); });
  const auto with_body = [](std::size_t bytes) {
    return "GET /snapshot HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: " +
           std::to_string(bytes) + "\r\n\r\n" + std::string(bytes, 'b');
  };
  EXPECT_EQ(status_of(server.port(), with_body(kMaxBodyBytes + 1)), 413);
  EXPECT_EQ(status_of(server.port(), with_body(kMaxBodyBytes)), 200) << "at the cap: read";
  // Announced only, never sent: refused from the header alone.
  EXPECT_EQ(status_of(server.port(),
                      "POST / HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 1000000000\r\n\r\n"),
            413);
}

TEST(WebServer, TheHostFieldIsCheckedStrictly) {
  WebServer server({.chart_js = fake_chart_js(), .three_js = fake_three_js()},
                   [] { return std::string("{}"); });
  const auto with = [&](const std::string& fields, const std::string& target = "/snapshot") {
    return status_of(server.port(),
                     "GET " + target + " HTTP/1.1\r\n" + fields + "Connection: close\r\n\r\n");
  };
  const std::string port = std::to_string(server.port());
  EXPECT_EQ(with("Host: 127.0.0.1:" + port + "\r\n"), 200);
  EXPECT_EQ(with("Host: localhost\r\n"), 200);
  EXPECT_EQ(with("Host: LOCALHOST:" + port + "\r\n"), 200) << "names are case-insensitive";
  EXPECT_EQ(with("Host: LocalHost\r\n"), 200);
  EXPECT_EQ(with("Host: [::1]:" + port + "\r\n"), 200);
  EXPECT_EQ(with("Host: 127.0.0.2\r\n"), 200);
  EXPECT_EQ(with("Host: \r\n"), 403) << "an empty Host";
  EXPECT_EQ(with(""), 400) << "no Host (HTTP/1.1 needs one)";
  EXPECT_EQ(with("Host: 127.0.0.1\r\nHost: attacker.example\r\n"), 400) << "two Hosts";
  EXPECT_EQ(with("Host: attacker.example\r\nHost: 127.0.0.1\r\n"), 400) << "two Hosts";
  EXPECT_EQ(with("Host: 127.0.0.1\r\nHost: 127.0.0.1\r\n"), 400) << "two Hosts, even equal";
  EXPECT_EQ(with("Host: attacker.example\r\n"), 403);
  EXPECT_EQ(with("Host: 127.0.0.1.attacker.example\r\n"), 403);
  EXPECT_EQ(with("Host: localhost.attacker.example\r\n"), 403);
  EXPECT_EQ(with("Host: 127.0.0.1:80x\r\n"), 403) << "a port that is not digits";
  EXPECT_EQ(with("Host: [::1\r\n"), 403);
  EXPECT_EQ(with("Host: 127.0.0.1\r\n", "http://attacker.example/snapshot"), 400)
      << "an absolute target names another host";
  EXPECT_EQ(status_of(server.port(), "GET /snapshot HTTP/1.0\r\n\r\n"), 403)
      << "HTTP/1.0 without a Host: not known to be this host";
}

TEST(WebServer, ARequestMustArriveWholeWithinItsDeadlineHoweverItTrickles) {
  WebServer server({.chart_js = fake_chart_js(), .three_js = fake_three_js(),
                    .request_deadline_s = 1.0},
                   [] { return std::string("{}"); });
  Raw slow(server.port());
  ASSERT_TRUE(slow.send_all("GET /snapshot HTTP/1.1\r\nHost: 127.0.0.1\r\n"));
  const auto t0 = std::chrono::steady_clock::now();
  int lines = 0;
  // A line every 50 ms, each well within any per-read timeout, until the server closes.
  while (!slow.closed() && std::chrono::steady_clock::now() - t0 < 20s) {
    if (!slow.send_all("X-Slow-" + std::to_string(++lines) + ": 1\r\n")) break;
    std::this_thread::sleep_for(50ms);  // the attack's pace, not a wait for the server
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(s, 20.0) << "still open after " << lines << " lines";
  EXPECT_GE(s, 0.9) << "closed before its deadline";
  EXPECT_EQ(slow.status(), 0) << "no answer to a request never finished: " << slow.got();
}

TEST(WebServer, MoreIdleOrSlowConnectionsThanPlacesKeepNobodyOut) {
  WebServer server({.chart_js = fake_chart_js(), .three_js = fake_three_js()},
                   [] { return std::string("{\"ok\":1}"); });
  // Three times the places, each sending half a request and then nothing.
  std::vector<std::unique_ptr<Raw>> idle;
  for (std::size_t i = 0; i < 3 * (8 + kMaxOtherConnections); ++i) {
    idle.push_back(std::make_unique<Raw>(server.port()));
    ASSERT_TRUE(idle.back()->ok());
    ASSERT_TRUE(idle.back()->send_all("GET /snapshot HTTP/1.1\r\nHost: 127.0.0.1\r\n"));
  }
  for (int i = 0; i < 20; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(status_of(server.port(), "GET /snapshot HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"), 200);
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 2s);
  }
  // The server holds at most its places: the oldest of the idle ones were closed.
  std::size_t closed = 0;
  for (auto& c : idle) closed += c->closed() ? 1 : 0;
  EXPECT_GE(closed, idle.size() - (8 + kMaxOtherConnections)) << "of " << idle.size();
}

TEST(WebServer, AClientThatDoesNotTakeItsAnswerIsClosedAfterTheAnswersDeadline) {
  const std::string big_js = std::filesystem::temp_directory_path() /
                             ("webview-big-" + std::to_string(getpid()) + ".js");
  std::ofstream(big_js) << std::string(8 << 20, 'x');  // more than socket buffers hold
  WebServer server({.chart_js = fake_chart_js(), .three_js = big_js, .response_deadline_s = 1.0},
                   [] { return std::string("{\"ok\":1}"); });
  std::vector<std::unique_ptr<Raw>> stalled;
  for (int i = 0; i < 20; ++i) {
    stalled.push_back(std::make_unique<Raw>(server.port(), 4096));
    ASSERT_TRUE(stalled.back()->send_all("GET /three.js HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"));
  }
  for (int i = 0; i < 10; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(status_of(server.port(), "GET /snapshot HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"), 200);
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 2s);
  }
  // Each stalled one is closed by the server (its side leaves ESTABLISHED, its unsent rest
  // given up): reading now gives what the kernel still held, then the end, short of the file.
  EXPECT_TRUE(teleop::testing::wait_until([&] { return established_at(server.port()) == 0; }, 10s,
                                          "every stalled answer closed by the server"))
      << established_at(server.port()) << " still open";
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(stalled[i]->read_to_close(10s));
    EXPECT_LT(stalled[i]->got().size(), std::size_t{8 << 20});
  }
  std::filesystem::remove(big_js);
}

// Out of descriptors (the process's limit reached while a client waits in the backlog), the
// server says so once, not at each 100 ms retry, says when it accepts again, and then serves
// the client that waited.
TEST(WebServer, OutOfDescriptorsItSaysSoOnceAndServesTheClientThatWaited) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "under the sanitizers: their runtime needs descriptors of its own (UBSan's "
                  "check of a dynamic type opens a pipe) and aborts when the test takes them "
                  "all; deploy/test.sh --no-sanitize runs this test";
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  GTEST_SKIP() << "under the sanitizers: their runtime needs descriptors of its own (UBSan's "
                  "check of a dynamic type opens a pipe) and aborts when the test takes them "
                  "all; deploy/test.sh --no-sanitize runs this test";
#endif
#endif
  WebServer server({.chart_js = fake_chart_js(), .three_js = fake_three_js()},
                   [] { return std::string("{\"ok\":1}"); });
  const std::string get = "GET /snapshot HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  ASSERT_EQ(status_of(server.port(), get), 200);
  int highest = 0;
  for (const auto& e : std::filesystem::directory_iterator("/proc/self/fd"))
    highest = std::max(highest, std::stoi(e.path().filename().string()));
  rlimit saved{};
  ASSERT_EQ(getrlimit(RLIMIT_NOFILE, &saved), 0);
  rlimit low = saved;
  low.rlim_cur = static_cast<rlim_t>(highest) + 32;
  ASSERT_LE(low.rlim_cur, saved.rlim_max);

  ::testing::internal::CaptureStderr();
  ASSERT_EQ(setrlimit(RLIMIT_NOFILE, &low), 0);
  std::vector<int> filler;
  for (int fd; (fd = open("/dev/null", O_RDONLY | O_CLOEXEC)) >= 0;) filler.push_back(fd);
  const int open_errno = errno;
  ASSERT_FALSE(filler.empty());
  close(filler.back());  // one left: the client's own socket
  filler.pop_back();
  auto client = std::make_unique<Raw>(server.port());
  const bool sent = client->ok() && client->send_all(get);
  // The shortage lasts 0.5 s (the attack's length, not a wait for the server): five of the
  // server's retries, each failing.
  std::this_thread::sleep_for(500ms);
  for (int fd : filler) close(fd);
  setrlimit(RLIMIT_NOFILE, &saved);
  client->read_answer(5s);
  const std::string log = ::testing::internal::GetCapturedStderr();

  EXPECT_EQ(open_errno, EMFILE);
  ASSERT_TRUE(sent) << "the client could not connect while the server was out of descriptors";
  EXPECT_EQ(client->status(), 200) << client->got() << "\n" << log;
  std::size_t warned = 0;
  for (auto at = log.find("cannot accept a connection"); at != std::string::npos;
       at = log.find("cannot accept a connection", at + 1))
    ++warned;
  EXPECT_EQ(warned, 1u) << log;
  EXPECT_NE(log.find("Too many open files"), std::string::npos) << log;
  const std::string again = "accepting connections again, after ";
  const auto at = log.find(again);
  ASSERT_NE(at, std::string::npos) << log;
  EXPECT_GE(std::stoi(log.substr(at + again.size())), 2) << log;
  EXPECT_EQ(status_of(server.port(), get), 200);
}

}  // namespace
}  // namespace teleop::webview
