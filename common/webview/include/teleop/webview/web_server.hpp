#pragma once
// A read-only live view over HTTP (docs/webview.md): the page, Debian's Chart.js and
// three.js, the arm model (/model), the latest snapshot once (/snapshot) and as server-sent
// events (/events). GET only: anything else 405.
//
// Memory is bounded however long it runs: the server keeps only the latest snapshot (one
// string, replaced at each tick) and serves at most `max_clients` event streams at once
// (503 beyond), with at most kMaxQueuedConnections accepted connections waiting for a
// thread (the listener accepts no more until one is taken, so a flood of connections stays
// with the kernel, delayed, and never takes the process's file descriptors). The snapshot is
// built on the server's own ticker thread by `snapshot()`, which takes whatever locks its
// owner needs for a moment; the HTTP threads only copy the latest string and write it, so a
// slow or vanished client never blocks the caller's threads (the owner's DDS listeners
// included).

#include <cstddef>
#include <functional>
#include <memory>
#include <string>

namespace teleop::webview {

/// Where Debian's libjs-chart.js installs Chart.js (the UMD build the page loads).
inline constexpr const char* kDebianChartJs = "/usr/share/javascript/chart.js/chart.min.js";
/// Where Debian's libjs-three installs three.js (the build that defines the global THREE).
inline constexpr const char* kDebianThreeJs = "/usr/share/javascript/three/three.min.js";

/// Accepted connections that may wait for an HTTP thread.
inline constexpr std::size_t kMaxQueuedConnections = 32;

struct WebServerOptions {
  std::string bind = "127.0.0.1";         // loopback by default: the page shows the rig
  int port = 0;                           // 0: any free port (port() says which)
  std::string chart_js = kDebianChartJs;  // read once at construction, served as /chart.js
  std::string three_js = kDebianThreeJs;  // read once at construction, served as /three.js
  std::string model_json = "null";        // served as /model (arm_model_json(), live.hpp)
  double rate_hz = 20.0;                  // snapshots built and pushed per second
  int max_clients = 8;                    // event streams at once; more get 503
};

class WebServer {
 public:
  /// Reads Chart.js and three.js (ResourceError naming the file and the package when one is
  /// missing),
  /// binds (ResourceError when the address or port cannot be had), then starts the ticker
  /// and the HTTP threads. `snapshot` returns one JSON document; it is called on the ticker
  /// thread only, `rate_hz` times a second.
  WebServer(WebServerOptions options, std::function<std::string()> snapshot);
  /// Ends every event stream, stops the HTTP threads and the ticker.
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  /// The port bound (the one asked for, or the one the kernel chose for 0).
  int port() const;
  const std::string& bind() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The page's files as built into the library (common/webview/web/): "/", "/app.js" and
/// "/arm3d.js" (the arm's forward kinematics and its 3-D drawing).
const std::string& index_html();
const std::string& app_js();
const std::string& arm3d_js();

}  // namespace teleop::webview
