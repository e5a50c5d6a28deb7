#include "teleop/webview/web_server.hpp"

#include <arpa/inet.h>
#include <httplib.h>
#include <sys/socket.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <fstream>
#include <iterator>
#include <mutex>
#include <sstream>
#include <thread>
#include <utility>
#include <vector>

#include "teleop/core/error.hpp"
#include "teleop/core/log.hpp"

namespace teleop::webview {

namespace {

/// "127.0.0.1:8080" -> "127.0.0.1", "[::1]:80" -> "::1", "localhost" -> "localhost".
std::string host_name(const std::string& host) {
  if (!host.empty() && host[0] == '[') return host.substr(1, host.find(']') - 1);
  return host.substr(0, host.find(':'));
}

/// 127.0.0.0/8 as a dotted quad, "localhost" or "::1".
bool is_loopback(const std::string& name) {
  if (name == "localhost" || name == "::1") return true;
  in_addr a{};
  return inet_pton(AF_INET, name.c_str(), &a) == 1 && (ntohl(a.s_addr) >> 24) == 127;
}

/// httplib's thread pool with a bounded queue. httplib 0.11's own queues every accepted
/// connection without limit, each holding its socket: a flood of connections that send
/// nothing would take the process's file descriptors (and with them the monitor's report).
/// Here the listener waits while `max_queued` connections are waiting for a thread, so the
/// rest stay with the kernel, unaccepted (in the listen backlog, or retried by the client).
class BoundedPool final : public httplib::TaskQueue {
 public:
  BoundedPool(std::size_t threads, std::size_t max_queued) : max_queued_(max_queued) {
    for (std::size_t i = 0; i < threads; ++i) threads_.emplace_back([this] { work(); });
  }
  ~BoundedPool() override = default;
  BoundedPool(const BoundedPool&) = delete;
  BoundedPool& operator=(const BoundedPool&) = delete;

  void enqueue(std::function<void()> job) override {
    std::unique_lock lock(mutex_);
    // httplib calls enqueue and shutdown from its listener thread alone, so a wait never
    // meets a shutdown; `shutdown_` guards another caller. A job is always queued: the
    // workers run every job before they end, and each job closes its connection's socket.
    room_.wait(lock, [this] { return jobs_.size() < max_queued_ || shutdown_; });
    jobs_.push_back(std::move(job));
    lock.unlock();
    ready_.notify_one();
  }

  void shutdown() override {
    {
      const std::lock_guard lock(mutex_);
      shutdown_ = true;
    }
    ready_.notify_all();
    room_.notify_all();
    for (auto& t : threads_) t.join();
  }

 private:
  void work() {
    for (;;) {
      std::function<void()> job;
      {
        std::unique_lock lock(mutex_);
        ready_.wait(lock, [this] { return !jobs_.empty() || shutdown_; });
        if (jobs_.empty()) return;  // shutting down, nothing left
        job = std::move(jobs_.front());
        jobs_.pop_front();
      }
      room_.notify_one();
      job();
    }
  }

  const std::size_t max_queued_;
  std::mutex mutex_;
  std::condition_variable ready_, room_;
  std::deque<std::function<void()>> jobs_;
  bool shutdown_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace

struct WebServer::Impl {
  WebServerOptions options;
  std::function<std::string()> snapshot;
  std::string chart_js, three_js;
  httplib::Server server;
  int port = 0;

  // The latest snapshot only: bounded however long it runs.
  std::mutex mutex;
  std::condition_variable changed;
  std::shared_ptr<const std::string> latest;
  std::uint64_t generation = 0;
  bool stopping = false;
  std::atomic<int> clients{0};
  std::atomic<bool> listened{false};  // listen_after_bind() returned

  std::thread ticker, listener;

  std::pair<std::shared_ptr<const std::string>, std::uint64_t> current() {
    const std::lock_guard lock(mutex);
    return {latest, generation};
  }

  void publish(std::string json) {
    auto s = std::make_shared<const std::string>(std::move(json));
    {
      const std::lock_guard lock(mutex);
      latest = std::move(s);
      ++generation;
    }
    changed.notify_all();
  }

  void tick() {
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(1.0 / options.rate_hz));
    auto next = std::chrono::steady_clock::now() + period;
    std::unique_lock lock(mutex);
    while (!changed.wait_until(lock, next, [&] { return stopping; })) {
      lock.unlock();
      try {
        publish(snapshot());
      } catch (const std::exception& e) {
        log::warn("web view: snapshot failed: ", e.what());
      }
      next += period;
      if (const auto now = std::chrono::steady_clock::now(); next < now) next = now + period;
      lock.lock();
    }
  }

  static void no_store(httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_header("X-Content-Type-Options", "nosniff");
  }

  void routes() {
    const bool loopback = is_loopback(options.bind);
    server.set_pre_routing_handler([loopback](const httplib::Request& req, httplib::Response& res) {
      // Bound to loopback, it answers only to a loopback Host: a page of another site that
      // renames itself to 127.0.0.1 (DNS rebinding) cannot read the rig through a browser.
      if (const std::string host = req.get_header_value("Host");
          loopback && !host.empty() && !is_loopback(host_name(host))) {
        res.status = 403;
        res.set_content("403: Host '" + host.substr(0, 64) +
                            "' refused: this web view answers to 127.0.0.1 or localhost only\n",
                        "text/plain");
        return httplib::Server::HandlerResponse::Handled;
      }
      // Read-only: any method but GET (and HEAD, which httplib answers as GET) is refused.
      if (req.method == "GET" || req.method == "HEAD")
        return httplib::Server::HandlerResponse::Unhandled;
      res.status = 405;
      res.set_header("Allow", "GET, HEAD");
      res.set_content("405 method not allowed: the web view is read-only (GET only)\n",
                      "text/plain");
      return httplib::Server::HandlerResponse::Handled;
    });
    server.set_error_handler([](const httplib::Request&, httplib::Response& res) {
      if (res.status == 404 && res.body.empty()) {
        res.set_content(
            "404 not found: /, /app.js, /arm3d.js, /chart.js, /three.js, /model, /snapshot, "
            "/events\n",
            "text/plain");
      }
    });
    server.Get("/", [](const httplib::Request&, httplib::Response& res) {
      no_store(res);
      res.set_content(index_html(), "text/html; charset=utf-8");
    });
    server.Get("/app.js", [](const httplib::Request&, httplib::Response& res) {
      no_store(res);
      res.set_content(app_js(), "text/javascript; charset=utf-8");
    });
    server.Get("/arm3d.js", [](const httplib::Request&, httplib::Response& res) {
      no_store(res);
      res.set_content(arm3d_js(), "text/javascript; charset=utf-8");
    });
    server.Get("/chart.js", [this](const httplib::Request&, httplib::Response& res) {
      res.set_header("X-Content-Type-Options", "nosniff");
      res.set_content(chart_js, "text/javascript; charset=utf-8");
    });
    server.Get("/three.js", [this](const httplib::Request&, httplib::Response& res) {
      res.set_header("X-Content-Type-Options", "nosniff");
      res.set_content(three_js, "text/javascript; charset=utf-8");
    });
    server.Get("/model", [this](const httplib::Request&, httplib::Response& res) {
      no_store(res);
      res.set_content(options.model_json, "application/json");
    });
    server.Get("/snapshot", [this](const httplib::Request&, httplib::Response& res) {
      no_store(res);
      res.set_content(*current().first, "application/json");
    });
    server.Get("/events", [this](const httplib::Request&, httplib::Response& res) {
      no_store(res);
      if (clients.fetch_add(1) >= options.max_clients) {
        clients.fetch_sub(1);
        res.status = 503;
        res.set_header("Retry-After", "5");
        res.set_content("503: " + std::to_string(options.max_clients) +
                            " event streams already open (the web view's limit)\n",
                        "text/plain");
        return;
      }
      auto sent = std::make_shared<std::uint64_t>(0);
      res.set_chunked_content_provider(
          "text/event-stream",
          [this, sent](std::size_t, httplib::DataSink& sink) {
            std::shared_ptr<const std::string> s;
            {
              // Waits for a snapshot newer than the last one sent; the lock is never held
              // while writing, so a slow client delays only its own thread.
              std::unique_lock lock(mutex);
              changed.wait_for(lock, std::chrono::seconds(1),
                               [&] { return stopping || generation != *sent; });
              if (stopping) return false;
              if (generation == *sent) {
                lock.unlock();
                static constexpr char kKeepAlive[] = ": keep-alive\n\n";
                return sink.write(kKeepAlive, sizeof(kKeepAlive) - 1);
              }
              s = latest;
              *sent = generation;
            }
            std::string event;
            event.reserve(s->size() + 8);
            event.append("data: ").append(*s).append("\n\n");
            return sink.write(event.data(), event.size());
          },
          [this](bool) { clients.fetch_sub(1); });
    });
  }
};

WebServer::WebServer(WebServerOptions options, std::function<std::string()> snapshot)
    : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  d.options = std::move(options);
  d.snapshot = std::move(snapshot);
  if (!(d.options.rate_hz > 0) || d.options.max_clients < 1) {
    throw Error("web view: rate and client limit must be positive");
  }
  const auto read = [](const std::string& path, const char* what, const char* package) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      throw ResourceError("web view: cannot read " + path + ": the page's " + what +
                          " are Debian's " + package + " (apt-get install " + package +
                          "; deploy/setup.sh installs it)");
    }
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  d.chart_js = read(d.options.chart_js, "charts", "libjs-chart.js");
  d.three_js = read(d.options.three_js, "3-D graphics", "libjs-three");
  d.publish(d.snapshot());
  // Each event stream holds a thread while it is open: room for all of them and a few
  // more for the page, /snapshot and a refused stream's 503.
  const auto threads = static_cast<std::size_t>(d.options.max_clients + 4);
  d.server.new_task_queue = [threads] { return new BoundedPool(threads, kMaxQueuedConnections); };
  d.server.set_keep_alive_timeout(2);
  d.server.set_read_timeout(5);
  d.server.set_write_timeout(5);  // a stalled client is dropped, its thread freed
  d.server.set_payload_max_length(64 * 1024);
  // SO_REUSEADDR only: httplib's default adds SO_REUSEPORT, with which a second monitor on
  // the same port would bind too and the kernel would share the connections between them.
  d.server.set_socket_options([](int sock) {
    const int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  d.routes();
  if (d.options.port == 0) {
    d.port = d.server.bind_to_any_port(d.options.bind);
  } else {
    d.port = d.server.bind_to_port(d.options.bind, d.options.port) ? d.options.port : -1;
  }
  if (d.port <= 0) {
    throw ResourceError("web view: cannot listen on " + d.options.bind + ":" +
                        std::to_string(d.options.port) +
                        " (address not on this host, or port in use)");
  }
  d.listener = std::thread([&d] {
    d.server.listen_after_bind();
    d.listened = true;
  });
  // httplib's stop() does nothing until the listener runs: wait for it, so that a server
  // destroyed at once still stops.
  while (!d.server.is_running() && !d.listened) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  d.ticker = std::thread([&d] { d.tick(); });
}

WebServer::~WebServer() {
  Impl& d = *impl_;
  {
    const std::lock_guard lock(d.mutex);
    d.stopping = true;
  }
  d.changed.notify_all();
  d.server.stop();  // once only: the constructor waited for the listener to run
  if (d.listener.joinable()) d.listener.join();
  if (d.ticker.joinable()) d.ticker.join();
}

int WebServer::port() const { return impl_->port; }
const std::string& WebServer::bind() const { return impl_->options.bind; }

}  // namespace teleop::webview
