// teleop-bench-hand-backends: per hand backend, against its SIMULATED hardware in the same run,
// at each command rate the backend takes, two latencies of teleop-hand-server (the real
// executable, over real Fast DDS on this machine):
//   - operator sample -> hardware: from this program's publishing of a teleop/hand/command (it
//     stands where teleop-mapper publishes an operator sample's command) to that command's
//     setpoint reaching the SIMULATED hardware: the CAN hand applying the vector
//     (teleop::hand_sim::SimulatedCanHand over the UDP bus, in this process), a Dynamixel
//     servo taking the goal (teleop::dynamixel::SimulatedChain on a pty, in this process), the
//     ros2_control controller's topic delivering it (a reader of /<controller>/commands in this
//     process, beside teleop-ros2-control-sim, which takes the same samples);
//   - command -> measured state on the topic: from the same publishing to the first
//     teleop/hand/state that names the command as applied (applied_command_seq).
// All times are CLOCK_MONOTONIC, one clock for every process of the machine. A command is
// recognised at the hardware by its value: one joint walks a triangle in steps larger than the
// backend's resolution (CAN counts, servo ticks), the others stay; a setpoint is attributed to
// the latest command of that value sent before it arrived, and counted once. Commands that the
// server merged (its rate limit: the latest wins) or cut (its speed limit) arrive as no
// command's value and are not counted: the output says how many arrived of those sent.
// Prints a table and, with --out, a JSON file; asserts nothing (docs/bench.md).

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <teleop/idl/ros2_std/standard_msgsPubSubTypes.h>

#include "teleop/can/bus_config.hpp"
#include "teleop/config/hand_profile.hpp"
#include "teleop/core/stats.hpp"
#include "teleop/core/time.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dynamixel/dynamixel_hand.hpp"
#include "teleop/dynamixel/pty_chain.hpp"
#include "teleop/dynamixel/simulated_chain.hpp"
#include "teleop/hand_sim/simulated_can_hand.hpp"

extern char** environ;

namespace {

using namespace teleop;
namespace tdds = teleop::dds;
using namespace std::chrono_literals;
namespace fdds = eprosima::fastdds::dds;

/// Setpoints seen at the hardware: the tagged joint's value and when it arrived.
class Arrivals {
 public:
  void add(std::int64_t t_ns, double value) {
    const std::lock_guard lock(mutex_);
    events_.push_back({t_ns, value});
  }
  std::vector<std::pair<std::int64_t, double>> take() {
    const std::lock_guard lock(mutex_);
    return std::exchange(events_, {});
  }

 private:
  std::mutex mutex_;
  std::vector<std::pair<std::int64_t, double>> events_;
};

/// A child process (posix_spawn), its output in a log file; SIGTERM and a wait at the end.
class Child {
 public:
  Child(const std::string& exe, const std::vector<std::string>& args, const std::string& log)
      : log_(log) {
    std::vector<std::string> all = {exe};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    const int rc = posix_spawn(&pid_, exe.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) throw std::runtime_error("cannot start " + exe);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() { stop(); }
  /// SIGTERM, then at most 5 s; its exit code (-1: killed).
  int stop() {
    if (pid_ <= 0) return code_;
    ::kill(pid_, SIGTERM);
    int status = 0;
    for (int i = 0; i < 500; ++i) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = 0;
        code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        return code_;
      }
      std::this_thread::sleep_for(10ms);
    }
    ::kill(pid_, SIGKILL);
    waitpid(pid_, &status, 0);
    pid_ = 0;
    return code_ = -1;
  }
  bool running() {
    if (pid_ <= 0) return false;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = 0;
      code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      return false;
    }
    return true;
  }
  std::string log_text() const {
    std::ifstream in(log_);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

 private:
  std::string log_;
  pid_t pid_ = 0;
  int code_ = -1;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("no '" + from + "' to replace");
  return text.replace(at, from.size(), to);
}

/// The SIMULATED hardware of one backend and how the hand server is started on it.
struct Setup {
  std::vector<std::string> server_args;
  MappingMode mode = MODE_JOINT;
  std::vector<double> rest;  // every joint's value; the tagged one walks from lo
  std::size_t tagged = 0;
  double lo = 0.0, step = 0.0;
  int steps = 0;                        // the triangle's half period, in steps
  std::function<void()> stop_hardware;  // nullptr: nothing in this process
  std::unique_ptr<Child> sim;           // a SIMULATED node in its own process
};

struct Options {
  std::string bin_dir = TELEOP_BIN_DIR;
  std::string source_dir = TELEOP_SOURCE_DIR;
  std::string work_dir;
  int domain = 0;
  double duration_s = 5.0;
};

/// CAN over the UDP bus: the SAH profile, the SIMULATED hand in a thread of this process.
Setup can_setup(const Options& o, Arrivals& arrivals) {
  Setup s;
  const std::string config = o.work_dir + "/can_udp.yaml";
  std::ofstream(config) << "can:\n  interface: udp\n";
  s.server_args = {"--hand", "sah", "--config", config};
  const hand::HandProfile p = hand::sah_profile();
  for (const auto& j : p.joints) s.rest.push_back(j.safe);
  s.tagged = 5;  // index_proximal, 0..90 deg
  s.lo = 0.2;
  s.step = 0.001;  // 10 CAN counts of 1e-4 rad
  s.steps = 1000;
  hand_sim::HandSimConfig c;
  c.profile = p;
  c.can.interface = "udp";
  auto stop = std::make_shared<std::atomic<bool>>(false);
  auto ready = std::make_shared<std::atomic<bool>>(false);
  auto thread = std::make_shared<std::thread>([c, stop, ready, &arrivals, domain = o.domain] {
    const std::unique_ptr<can::Bus> bus = can::open_bus(c.can, can::BusEnd::kHand, domain);
    hand_sim::SimulatedCanHand hand(c, {}, *bus);
    hand.set_applied_observer(
        [&](std::uint8_t, std::span<const double> v, std::int64_t t) { arrivals.add(t, v[5]); });
    hand.start(monotonic_ns());
    ready->store(true);
    while (!stop->load()) {
      if (const auto f = bus->receive(1)) hand.on_frame(*f, monotonic_ns());
      hand.tick(monotonic_ns());
    }
  });
  while (!ready->load()) std::this_thread::sleep_for(1ms);
  s.stop_hardware = [stop, thread] {
    stop->store(true);
    thread->join();
  };
  return s;
}

/// Dynamixel: the 12-servo ADAPT-style profile, its SIMULATED chain on a pty in this process.
Setup dynamixel_setup(const Options& o, Arrivals& arrivals) {
  Setup s;
  const std::string profile_file = o.source_dir + "/config/hands/adapt_dynamixel.yaml";
  const hand::HandProfile p = config::load_hand_profile(profile_file);
  const dynamixel::DynamixelConfig dc = dynamixel::load_dynamixel_config(profile_file, p);
  std::vector<dynamixel::SimServoSpec> servos;
  for (std::size_t j = 0; j < dc.joints.size(); ++j) {
    const dynamixel::DynamixelJoint& d = dc.joints[j];
    dynamixel::SimServoSpec spec;
    spec.id = static_cast<std::uint8_t>(d.id);
    spec.model = dc.model_number();
    spec.position_ticks = static_cast<std::int32_t>(
        std::lround(d.zero_ticks + d.direction * d.ticks_per_unit * p.joints[j].safe));
    spec.min_position_ticks = d.min_ticks;
    spec.max_position_ticks = d.max_ticks;
    servos.push_back(spec);
    s.rest.push_back(p.joints[j].safe);
  }
  const std::string link = o.work_dir + "/adapt-tty";
  auto chain = std::make_shared<dynamixel::PtyChain>(dynamixel::SimulatedChain(servos), link);
  s.tagged = 3;  // index_mcp
  const dynamixel::DynamixelJoint tag = dc.joints[s.tagged];
  chain->with_chain([&](dynamixel::SimulatedChain& c) {
    c.set_goal_observer([&arrivals, tag](std::uint8_t id, std::int32_t ticks, std::int64_t t) {
      if (id != tag.id) return;
      arrivals.add(t, (ticks - tag.zero_ticks) / (tag.direction * tag.ticks_per_unit));
    });
  });
  s.server_args = {"--hand", profile_file, "--device", link};
  s.mode = MODE_DIRECT;
  s.lo = 0.2;
  s.step = 0.001;  // 2 ticks of 2048 a unit
  s.steps = 600;
  s.stop_hardware = [chain]() mutable { chain.reset(); };
  return s;
}

/// A reader of a forward position controller's topic, beside the SIMULATED node's.
class CommandTap : public fdds::DataReaderListener {
 public:
  CommandTap(int domain, const std::string& topic, std::size_t tagged, Arrivals& arrivals)
      : tagged_(tagged), arrivals_(arrivals) {
    // Fast DDS's own defaults, not the default profile the project's participants load.
    fdds::DomainParticipantQos pq;
    pq.transport().use_builtin_transports = true;
    participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
        static_cast<fdds::DomainId_t>(domain), pq);
    if (participant_ == nullptr) throw std::runtime_error("no DDS participant");
    fdds::TypeSupport type(new std_msgs::msg::dds_::Float64MultiArray_PubSubType());
    type.register_type(participant_);
    fdds::Topic* t =
        participant_->create_topic(topic, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    fdds::Subscriber* sub = participant_->create_subscriber(fdds::SubscriberQos());
    fdds::DataReaderQos q;
    q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 100;
    if (t == nullptr || sub == nullptr || sub->create_datareader(t, q, this) == nullptr) {
      throw std::runtime_error("cannot read " + topic);
    }
  }
  ~CommandTap() override {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  void on_data_available(fdds::DataReader* reader) override {
    std_msgs::msg::dds_::Float64MultiArray_ sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      const std::int64_t t = monotonic_ns();
      if (info.valid_data && sample.data().size() > tagged_)
        arrivals_.add(t, sample.data()[tagged_]);
    }
  }

 private:
  using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;
  std::size_t tagged_;
  Arrivals& arrivals_;
  fdds::DomainParticipant* participant_ = nullptr;
};

/// ros2_control: config/hands/sah_ros2_control.yaml on teleop-ros2-control-sim (a separate
/// process), the command topic also read here.
Setup ros2_control_setup(const Options& o, Arrivals& arrivals) {
  Setup s;
  std::string text = slurp(o.source_dir + "/config/hands/sah_ros2_control.yaml");
  text = replaced(text, "domain: 0", "domain: " + std::to_string(o.domain));
  text = replaced(text, "command_rate_hz: 500", "command_rate_hz: 1000");
  const std::string profile = o.work_dir + "/sah_ros2_control.yaml";
  std::ofstream(profile) << text;
  const hand::HandProfile p = hand::sah_profile();
  std::string joints;
  for (const auto& j : p.joints) {
    joints += (joints.empty() ? "" : ",") + j.name;
    s.rest.push_back(j.safe);
  }
  s.sim = std::make_unique<Child>(
      o.bin_dir + "/teleop-ros2-control-sim",
      std::vector<std::string>{"--domain", std::to_string(o.domain), "--joints", joints,
                               "--joint-states-topic", "/hand/joint_states", "--controller-name",
                               "hand_position_controller", "--rate", "1000"},
      o.work_dir + "/ros2-control-sim.log");
  s.tagged = 5;
  s.lo = 0.2;
  s.step = 0.001;
  s.steps = 1000;
  auto tap = std::make_shared<CommandTap>(o.domain, "rt/hand_position_controller/commands",
                                          s.tagged, arrivals);
  s.stop_hardware = [tap]() mutable { tap.reset(); };
  s.server_args = {"--hand", profile};
  return s;
}

struct Result {
  std::string backend;
  double rate_hz = 0;
  std::size_t sent = 0, reached = 0, confirmed = 0;
  Series to_hardware_us, to_state_us;
};

/// One backend at one rate.
Result run(const std::string& backend, double rate_hz, const Options& o) {
  Arrivals arrivals;
  Setup s = backend == "can"         ? can_setup(o, arrivals)
            : backend == "dynamixel" ? dynamixel_setup(o, arrivals)
                                     : ros2_control_setup(o, arrivals);
  std::mutex mutex;
  std::map<std::uint64_t, std::int64_t> confirmed_at;  // applied seq -> first state with it
  tdds::Participant participant({o.domain, "", "bench-hand-backends"});
  tdds::Writer<HandCommandPubSubType> writer(participant, tdds::kHandCommand);
  tdds::Reader<HandStatePubSubType> reader(participant, tdds::kHandState,
                                           [&](const HandState& st, const tdds::SampleMeta&) {
                                             const std::int64_t t = monotonic_ns();
                                             const std::lock_guard lock(mutex);
                                             confirmed_at.emplace(st.applied_command_seq(), t);
                                           });
  std::vector<std::string> args = s.server_args;
  args.insert(args.end(), {"--domain", std::to_string(o.domain)});
  Child server(o.bin_dir + "/teleop-hand-server", args,
               o.work_dir + "/hand-server-" + backend + ".log");
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  for (;;) {
    {
      const std::lock_guard lock(mutex);
      if (!confirmed_at.empty() && writer.matched() >= 1) break;
    }
    if (!server.running() || std::chrono::steady_clock::now() > deadline) {
      std::fprintf(stderr, "%s\n", server.log_text().c_str());
      throw std::runtime_error(backend + ": the hand server did not come up");
    }
    std::this_thread::sleep_for(10ms);
  }

  std::uint64_t seq = 0;
  std::vector<std::int64_t> sent_ns(1, 0);
  std::vector<int> level(1, -1);  // the tagged joint's step of each seq; -1: warm-up
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate_hz));
  auto next = std::chrono::steady_clock::now();
  const auto send = [&](int k) {
    std::vector<double> v = s.rest;
    v[s.tagged] = s.lo + s.step * std::max(k, 0);
    HandCommand c;
    c.header().seq(++seq);
    c.header().stamp_ns(realtime_ns());
    c.header().origin_stamp_ns(c.header().stamp_ns());
    c.header().source("bench-hand-backends");
    c.mode(s.mode);
    c.joints(v);
    sent_ns.push_back(monotonic_ns());
    level.push_back(k);
    (void)writer.write(c);
    next += period;
    std::this_thread::sleep_until(next);
  };
  // Warm-up: 0.5 s at the start value, which the speed limit reaches from the safe pose.
  for (int i = 0; i < static_cast<int>(rate_hz / 2); ++i) send(-1);
  (void)arrivals.take();
  const std::uint64_t first = seq + 1;
  const int n = static_cast<int>(rate_hz * o.duration_s);
  for (int i = 0; i < n; ++i) {
    const int phase = i % (2 * s.steps);
    send(phase < s.steps ? phase : 2 * s.steps - phase);
  }
  std::this_thread::sleep_for(300ms);  // the last ones on their way
  const int server_code = server.stop();
  if (server_code != 0)
    std::fprintf(stderr, "bench: %s: hand server exit %d\n", backend.c_str(), server_code);
  if (s.stop_hardware) s.stop_hardware();
  if (s.sim) (void)s.sim->stop();

  Result r;
  r.backend = backend;
  r.rate_hz = rate_hz;
  r.sent = static_cast<std::size_t>(n);
  // Each setpoint at the hardware: the latest command of its value sent before it, once.
  std::map<int, std::vector<std::uint64_t>> by_level;
  for (std::uint64_t q = first; q <= seq; ++q) by_level[level[q]].push_back(q);
  std::vector<bool> reached(seq + 1, false);
  for (const auto& [t, v] : arrivals.take()) {
    const int k = static_cast<int>(std::lround((v - s.lo) / s.step));
    if (std::abs(v - (s.lo + s.step * k)) > 0.3 * s.step) continue;  // not a command's value
    const auto it = by_level.find(k);
    if (it == by_level.end()) continue;
    const auto& seqs = it->second;
    const auto after =
        std::upper_bound(seqs.begin(), seqs.end(), t,
                         [&](std::int64_t time, std::uint64_t q) { return time < sent_ns[q]; });
    if (after == seqs.begin()) continue;
    const std::uint64_t q = *std::prev(after);
    if (reached[q]) continue;
    reached[q] = true;
    ++r.reached;
    r.to_hardware_us.add(static_cast<double>(t - sent_ns[q]) * 1e-3);
  }
  const std::lock_guard lock(mutex);
  for (const auto& [q, t] : confirmed_at) {
    if (q < first || q > seq) continue;
    ++r.confirmed;
    r.to_state_us.add(static_cast<double>(t - sent_ns[q]) * 1e-3);
  }
  return r;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0f", v);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{
      "teleop-bench-hand-backends: per hand backend and rate, operator sample -> the "
      "SIMULATED hardware and command -> teleop/hand/state (p50, p99; printed only)"};
  Options o;
  std::vector<std::string> backends = {"can", "dynamixel", "ros2_control"};
  std::string out;
  cli.add_option("--backends", backends, "of can, dynamixel, ros2_control")
      ->check(CLI::IsMember({"can", "dynamixel", "ros2_control"}));
  cli.add_option("--duration", o.duration_s, "s of commands per backend and rate")
      ->check(CLI::Range(1.0, 600.0));
  cli.add_option("--domain", o.domain, "the DDS domain (and so the UDP CAN bus's ports)")
      ->check(CLI::Range(0, 232));
  cli.add_option("--bin-dir", o.bin_dir,
                 "where teleop-hand-server and teleop-ros2-control-sim are");
  cli.add_option("--out", out, "also write the figures to this JSON file");
  CLI11_PARSE(cli, argc, argv);
  char tmpl[] = "/tmp/teleop-bench-hand-backends-XXXXXX";
  if (mkdtemp(tmpl) == nullptr) {
    std::perror("mkdtemp");
    return 1;
  }
  o.work_dir = tmpl;
  // The rates each backend takes: the CAN hand and a ros2_control controller (command_rate_hz
  // up to 1000) 1 kHz; the Dynamixel chain its cycle rate, 500 Hz (12 servos with currents at
  // 3 Mbaud: 1.17 ms on the wire a cycle, docs/dynamixel.md, so not 1 kHz).
  const std::map<std::string, std::vector<double>> rates = {
      {"can", {100, 1000}}, {"dynamixel", {100, 500}}, {"ros2_control", {100, 1000}}};
  std::vector<Result> results;
  try {
    for (const std::string& b : backends) {
      for (double rate : rates.at(b)) {
        std::fprintf(stderr, "bench: hand backend %s at %.0f Hz, %.0f s\n", b.c_str(), rate,
                     o.duration_s);
        results.push_back(run(b, rate, o));
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "teleop-bench-hand-backends: %s (logs in %s)\n", e.what(),
                 o.work_dir.c_str());
    return 1;
  }
  std::printf(
      "Hand backends against their SIMULATED hardware (teleop-hand-server, us, CLOCK_MONOTONIC)\n");
  std::printf("%-13s %6s %6s %8s %12s %12s %10s %12s %12s\n", "backend", "Hz", "sent", "reached",
              "to hw p50", "to hw p99", "confirmed", "to state p50", "to state p99");
  for (const Result& r : results) {
    std::printf("%-13s %6.0f %6zu %8zu %12s %12s %10zu %12s %12s\n", r.backend.c_str(), r.rate_hz,
                r.sent, r.reached, fmt(r.to_hardware_us.percentile(50)).c_str(),
                fmt(r.to_hardware_us.percentile(99)).c_str(), r.confirmed,
                fmt(r.to_state_us.percentile(50)).c_str(),
                fmt(r.to_state_us.percentile(99)).c_str());
  }
  if (!out.empty()) {
    std::ofstream j(out);
    j << "[\n";
    for (std::size_t i = 0; i < results.size(); ++i) {
      const Result& r = results[i];
      j << "  {\"backend\": \"" << r.backend << "\", \"rate_hz\": " << r.rate_hz
        << ", \"sent\": " << r.sent << ", \"reached\": " << r.reached
        << ", \"to_hardware_p50_us\": " << r.to_hardware_us.percentile(50)
        << ", \"to_hardware_p99_us\": " << r.to_hardware_us.percentile(99)
        << ", \"confirmed\": " << r.confirmed
        << ", \"to_state_p50_us\": " << r.to_state_us.percentile(50)
        << ", \"to_state_p99_us\": " << r.to_state_us.percentile(99) << "}"
        << (i + 1 < results.size() ? "," : "") << "\n";
    }
    j << "]\n";
  }
  std::filesystem::remove_all(o.work_dir);
  return 0;
}
