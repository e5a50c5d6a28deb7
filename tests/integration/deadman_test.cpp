// teleop-tracker --deadman evdev:FIFO:KEY_SPACE, the real process over real Fast DDS: a named
// FIFO stands in for the input device (the test writes struct input_event records to it, as
// the kernel would), and a reader of the test's own on teleop/wrist sees what is published.
// The published deadman follows the key's press and release, and nothing else: not the
// synthetic source's own presses, not another key, not half a record; the device going away
// (the FIFO's writer closing) releases at once, is logged once, and the tracker keeps running
// and resumes when the device is back. An unknown key name is refused at start, on the
// command line and in the config.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/input.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <future>
#include <mutex>
#include <vector>

#include "support/process.hpp"
#include "teleop/dds/participant.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

/// The deadman of every wrist sample received, in order.
class WristLog {
 public:
  void add(bool deadman) {
    const std::lock_guard lock(mutex_);
    deadman_.push_back(deadman);
  }
  std::size_t size() const {
    const std::lock_guard lock(mutex_);
    return deadman_.size();
  }
  /// The deadman of the samples from index `from` on.
  std::vector<bool> since(std::size_t from) const {
    const std::lock_guard lock(mutex_);
    return {deadman_.begin() + static_cast<std::ptrdiff_t>(std::min(from, deadman_.size())),
            deadman_.end()};
  }
  /// True once a few samples received after index `from` all say `value` (a few: one sample
  /// may have been on its way when the action was taken).
  bool settled_since(std::size_t from, bool value) const {
    const std::vector<bool> s = since(from);
    if (s.size() < 5) return false;
    return std::all_of(s.end() - 3, s.end(), [&](bool d) { return d == value; });
  }

 private:
  mutable std::mutex mutex_;
  std::vector<bool> deadman_;
};

input_event key_event(std::uint16_t code, std::int32_t value) {
  input_event e{};
  e.type = EV_KEY;
  e.code = code;
  e.value = value;
  return e;
}

/// The FIFO's write end: the device as the tracker sees it.
class Device {
 public:
  explicit Device(std::string path) : path_(std::move(path)) {}
  ~Device() { close(); }
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

  /// Opens the write end; the open completes once the tracker has the FIFO open for reading
  /// (it tries every 0.5 s while the device is away). False if it did not within 5 s.
  bool plug_in() {
    auto opening =
        std::async(std::launch::async, [this] { return ::open(path_.c_str(), O_WRONLY); });
    if (opening.wait_for(scaled(5000ms)) != std::future_status::ready) {
      // Unblock the open with a reader of our own, then give up.
      const int reader = ::open(path_.c_str(), O_RDONLY | O_NONBLOCK);
      const int fd = opening.get();
      if (fd >= 0) ::close(fd);
      if (reader >= 0) ::close(reader);
      return false;
    }
    fd_ = opening.get();
    return fd_ >= 0;
  }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  /// Writes `size` bytes of `data` in one write: true when all were written.
  bool write_bytes(const void* data, std::size_t size) {
    return ::write(fd_, data, size) == static_cast<ssize_t>(size);
  }
  bool write_event(const input_event& e) { return write_bytes(&e, sizeof e); }

 private:
  std::string path_;
  int fd_ = -1;
};

std::size_t count_lines_with(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (const std::string& line : lines_of(text)) n += line.find(needle) != std::string::npos;
  return n;
}

TEST(Deadman, FollowsTheKeyOfTheDeviceAndReleasesWhenItGoesAway) {
  // A write to a FIFO whose reader went away raises SIGPIPE; this test wants the error code.
  std::signal(SIGPIPE, SIG_IGN);
  const std::string fifo = temp_path("pedal");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0) << fifo << ": " << std::strerror(errno);

  TestDomain domain;
  dds::Participant participant({domain.id(), "", "deadman-test"});
  WristLog wrist;
  dds::Reader<WristPosePubSubType> reader(
      participant, dds::kWrist,
      [&](const WristPose& s, const dds::SampleMeta&) { wrist.add(s.deadman()); });
  // The synthetic source holds its own dead-man 4 s in every 5 s: whatever it says must not
  // reach the topic.
  Process tracker("teleop-tracker", {"--domain", domain.str(), "--rate", "100", "--deadman",
                                     "evdev:" + fifo + ":KEY_SPACE"});
  ASSERT_TRUE(eventually([&] { return wrist.size() >= 100; }, 10s))
      << "no wrist samples: " << tracker.stderr_text();
  // What must not happen is watched over a number of the tracker's samples (each reads the
  // device first), not over a time: a loaded machine publishes fewer in a given time.
  const auto samples_after = [&](std::size_t from, std::size_t n) {
    return wait_until([&] { return wrist.size() >= from + n; }, 10s,
                      std::to_string(n) + " more wrist samples");
  };

  // No device yet (no writer): released all along, the source's presses notwithstanding.
  {
    const std::size_t from = wrist.size();
    ASSERT_TRUE(samples_after(from, 50)) << tracker.stderr_text();
    const std::vector<bool> s = wrist.since(from);
    EXPECT_EQ(std::count(s.begin(), s.end(), true), 0)
        << "deadman true with no device: the source's own dead-man was published";
  }

  Device device(fifo);
  ASSERT_TRUE(device.plug_in()) << "the tracker never opened " << fifo << ": "
                                << tracker.stderr_text();

  // A press written in two pieces 200 ms apart: nothing on the first, held on the second.
  const input_event press = key_event(KEY_SPACE, 1);
  std::size_t from = wrist.size();
  ASSERT_TRUE(device.write_bytes(&press, 10));
  {
    ASSERT_TRUE(samples_after(from, 10)) << tracker.stderr_text();
    const std::vector<bool> s = wrist.since(from);
    EXPECT_EQ(std::count(s.begin(), s.end(), true), 0) << "engaged on 10 bytes of a record";
  }
  from = wrist.size();
  ASSERT_TRUE(device.write_bytes(reinterpret_cast<const char*>(&press) + 10, sizeof press - 10));
  ASSERT_TRUE(eventually([&] { return wrist.settled_since(from, true); }, 1s))
      << "the split press was not taken: " << tracker.stderr_text();

  // Another key's release and an autorepeat of the switch's key: still held.
  from = wrist.size();
  ASSERT_TRUE(device.write_event(key_event(KEY_A, 0)));
  ASSERT_TRUE(device.write_event(key_event(KEY_SPACE, 2)));
  {
    ASSERT_TRUE(samples_after(from, 20)) << tracker.stderr_text();
    const std::vector<bool> s = wrist.since(from);
    EXPECT_EQ(std::count(s.begin(), s.end(), false), 0) << "KEY_A released the switch";
  }

  // Released: false.
  from = wrist.size();
  ASSERT_TRUE(device.write_event(key_event(KEY_SPACE, 0)));
  ASSERT_TRUE(eventually([&] { return wrist.settled_since(from, false); }, 1s));

  // Another key pressed: still released.
  from = wrist.size();
  ASSERT_TRUE(device.write_event(key_event(KEY_A, 1)));
  {
    ASSERT_TRUE(samples_after(from, 20)) << tracker.stderr_text();
    const std::vector<bool> s = wrist.since(from);
    EXPECT_EQ(std::count(s.begin(), s.end(), true), 0) << "KEY_A engaged the switch";
  }

  // Held, then the device goes away while held: released within a bounded time (the next
  // sample, 10 ms; 500 ms allows for a loaded machine), the tracker still publishing.
  from = wrist.size();
  ASSERT_TRUE(device.write_event(press));
  ASSERT_TRUE(eventually([&] { return wrist.settled_since(from, true); }, 1s));
  from = wrist.size();
  device.close();
  ASSERT_TRUE(eventually([&] { return wrist.settled_since(from, false); }, 500ms))
      << "still engaged after the device went away";
  // Three retry periods (0.5 s) later, 160 samples at 100 Hz: still running, still released,
  // the loss logged once.
  from = wrist.size();
  ASSERT_TRUE(samples_after(from, 160))
      << "the tracker stopped publishing while the device was away: " << tracker.stderr_text();
  ASSERT_TRUE(tracker.running()) << tracker.stderr_text();
  {
    const std::vector<bool> s = wrist.since(from);
    EXPECT_EQ(std::count(s.begin(), s.end(), true), 0);
  }
  EXPECT_EQ(count_lines_with(tracker.stderr_text(), "ended (end of file)"), 1u)
      << tracker.stderr_text();

  // The device back: released until a press (it may have been replugged with the pedal up),
  // then engaged again.
  ASSERT_TRUE(device.plug_in()) << "the tracker did not reopen " << fifo << ": "
                                << tracker.stderr_text();
  ASSERT_TRUE(
      eventually([&] { return count_lines_with(tracker.stderr_text(), "is back") == 1; }, 2s))
      << tracker.stderr_text();
  from = wrist.size();
  ASSERT_TRUE(device.write_event(press));
  ASSERT_TRUE(eventually([&] { return wrist.settled_since(from, true); }, 1s))
      << "the press after the device came back was not taken: " << tracker.stderr_text();

  EXPECT_EQ(tracker.stop(5s), 0) << tracker.stderr_text();
  // Three presses (one in two pieces), one release; KEY_A's two events ignored.
  EXPECT_NE(tracker.stderr_text().find("KEY_SPACE: 3 presses, 1 releases, 1 autorepeats; 2 other "
                                       "events ignored, 0 garbled records"),
            std::string::npos)
      << tracker.stderr_text();
}

TEST(Deadman, AnUnknownKeyNameIsRefusedNamingIt) {
  const std::string fifo = temp_path("pedal");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0) << fifo << ": " << std::strerror(errno);
  TestDomain domain;
  const std::string value = "evdev:" + fifo + ":KEY_NOSUCHKEY";
  Process tracker("teleop-tracker", {"--domain", domain.str(), "--deadman", value});
  const auto code = tracker.wait(10s);
  ASSERT_TRUE(code.has_value()) << "still running with an unknown key";
  EXPECT_EQ(*code, 2) << tracker.stderr_text();
  const auto lines = lines_of(tracker.stderr_text());
  ASSERT_EQ(lines.size(), 1u) << tracker.stderr_text();
  for (const std::string& needle : {std::string("--deadman"), "got '" + value + "'",
                                    std::string("unknown key 'KEY_NOSUCHKEY'")}) {
    EXPECT_NE(lines[0].find(needle), std::string::npos) << "'" << needle << "' not in " << lines[0];
  }
}

TEST(Deadman, AnUnknownKeyNameInTheConfigIsRefusedNamingTheFileAndTheKey) {
  const std::string fifo = temp_path("pedal");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0) << fifo << ": " << std::strerror(errno);
  const std::string config = temp_path("tracker.yaml");
  std::ofstream(config) << "deadman: \"evdev:" << fifo << ":KEY_NOSUCHKEY\"\n";
  TestDomain domain;
  Process tracker("teleop-tracker", {"--domain", domain.str(), "--config", config});
  const auto code = tracker.wait(10s);
  ASSERT_TRUE(code.has_value()) << "still running with an unknown key";
  EXPECT_EQ(*code, 2) << tracker.stderr_text();
  const auto lines = lines_of(tracker.stderr_text());
  ASSERT_EQ(lines.size(), 1u) << tracker.stderr_text();
  for (const std::string& needle :
       {config + ": deadman: ", std::string("unknown key 'KEY_NOSUCHKEY'")}) {
    EXPECT_NE(lines[0].find(needle), std::string::npos) << "'" << needle << "' not in " << lines[0];
  }
}

}  // namespace
}  // namespace teleop::testing
