#pragma once
// Test support: a SIMULATED CyberGlove behind a pseudo-terminal, speaking the binary
// protocol of docs/cyberglove.md as the glove's interface unit does (?G ?S ?R, U, T, G, S,
// ^C; "e?" for anything else), with the device's faults on demand: line noise, records cut
// short or broken by a stray NUL, silence, the glove pulled out of its unit, the device
// unplugged (the pseudo-terminal closed and its path removed) and plugged back in.
//
// The path the driver opens is a symbolic link to the pseudo-terminal, as /dev/serial/by-id
// names are to /dev/ttyUSBn: unplugging removes it, replugging makes a new terminal and
// links it again. Every whole record sent is kept, so a test compares the driver's samples
// with them value for value.

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace teleop::testing {

class SimulatedCyberGlove {
 public:
  SimulatedCyberGlove(std::string link, int sensors) : link_(std::move(link)), sensors_(sensors) {
    plug();
    thread_ = std::thread([this] { loop(); });
  }
  ~SimulatedCyberGlove() {
    stop_ = true;
    thread_.join();
    unplug_now();
  }
  SimulatedCyberGlove(const SimulatedCyberGlove&) = delete;
  SimulatedCyberGlove& operator=(const SimulatedCyberGlove&) = delete;

  /// The native sensor bytes of record k (1..254, never 0), a sweep over each sensor's range.
  static std::vector<std::uint8_t> values(std::uint64_t k, int sensors) {
    std::vector<std::uint8_t> v(static_cast<std::size_t>(sensors));
    for (int i = 0; i < sensors; ++i) {
      v[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(1 + (k * 3 + static_cast<std::uint64_t>(i) * 11) % 254);
    }
    return v;
  }

  /// Every whole record sent so far, in order.
  std::vector<std::vector<std::uint8_t>> sent() const {
    const std::lock_guard lock(mutex_);
    return sent_;
  }
  std::uint64_t records_sent() const {
    const std::lock_guard lock(mutex_);
    return sent_.size();
  }
  /// How many times the driver asked for the stream ('S') and configured it ('T').
  int stream_starts() const { return stream_starts_; }

  // Faults, each taking effect at the next record.
  /// Bytes of noise before the next record (NULs among them split it into frames).
  void inject(std::vector<std::uint8_t> bytes) {
    const std::lock_guard lock(mutex_);
    pending_noise_.insert(pending_noise_.end(), bytes.begin(), bytes.end());
  }
  /// The next record is cut after `bytes` bytes (a lost tail), not kept as sent.
  void cut_next_record(std::size_t bytes) { cut_next_ = bytes; }
  /// Neither records nor replies until false again.
  void set_silent(bool silent) { silent_ = silent; }
  /// The status byte says the glove is out of its interface unit.
  void set_glove_out(bool out) { glove_out_ = out; }
  /// The device goes away: its terminal closes and its path disappears.
  void unplug() {
    const std::lock_guard lock(fd_mutex_);
    unplug_now();
  }
  /// The device comes back at the same path (a new terminal behind it).
  void replug() {
    const std::lock_guard lock(fd_mutex_);
    plug();
  }

 private:
  void plug() {
    int slave = -1;
    if (::openpty(&master_, &slave, nullptr, nullptr, nullptr) != 0) {
      throw std::runtime_error("openpty failed");
    }
    // Raw from the start: a terminal in its default cooked mode would echo the glove's bytes
    // back to it as commands before the driver sets raw mode itself.
    termios t{};
    ::tcgetattr(slave, &t);
    ::cfmakeraw(&t);
    ::tcsetattr(slave, TCSANOW, &t);
    // Not inherited by the processes the test starts: a copy of the master in the driver's
    // process would keep the terminal up after unplug().
    ::fcntl(master_, F_SETFD, FD_CLOEXEC);
    ::fcntl(slave, F_SETFD, FD_CLOEXEC);
    const std::string name = ::ttyname(slave);
    // The glove keeps its own slave end open, so that the master never sees a hang-up
    // while the driver is between two opens.
    slave_ = slave;
    ::fcntl(master_, F_SETFL, O_NONBLOCK);
    std::filesystem::remove(link_);
    std::filesystem::create_symlink(name, link_);
    streaming_ = false;
    in_.clear();
  }
  void unplug_now() {
    std::error_code ec;
    std::filesystem::remove(link_, ec);
    if (master_ >= 0) ::close(master_);
    if (slave_ >= 0) ::close(slave_);
    master_ = slave_ = -1;
  }

  void send(const std::vector<std::uint8_t>& b) {
    std::size_t done = 0;
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
    while (done < b.size() && std::chrono::steady_clock::now() < end) {
      const ssize_t n = ::write(master_, b.data() + done, b.size() - done);
      if (n > 0) {
        done += static_cast<std::size_t>(n);
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));  // not a wait: a full line
      }
    }
  }

  void send_record(char header) {
    std::vector<std::uint8_t> v = values(record_index_++, sensors_);
    std::vector<std::uint8_t> b{static_cast<std::uint8_t>(header)};
    b.insert(b.end(), v.begin(), v.end());
    b.push_back(glove_out_ ? 0x80 : 0x81);  // status: bit 0 the glove in its unit
    b.push_back(0x00);
    std::vector<std::uint8_t> noise;
    {
      const std::lock_guard lock(mutex_);
      noise.swap(pending_noise_);
    }
    if (!noise.empty()) send(noise);
    if (const std::size_t cut = cut_next_.exchange(0); cut > 0 && cut < b.size()) {
      b.resize(cut);
      send(b);
      return;
    }
    send(b);
    if (!glove_out_) {
      const std::lock_guard lock(mutex_);
      sent_.push_back(std::move(v));
    }
  }

  /// Answers the commands complete in in_, leaving a partial one for later.
  void answer() {
    std::size_t i = 0;
    const auto reply = [&](std::vector<std::uint8_t> b) {
      b.push_back(0x00);
      send(b);
    };
    while (i < in_.size()) {
      const std::uint8_t c = in_[i];
      if (c == 0x03) {  // ^C: stop the stream
        streaming_ = false;
        ++i;
      } else if (c == '?') {
        if (i + 1 >= in_.size()) break;
        const std::uint8_t q = in_[i + 1];
        i += 2;
        if (q == 'G') {
          reply({'?', 'G', 3});
        } else if (q == 'S') {
          reply({'?', 'S', static_cast<std::uint8_t>(sensors_)});
        } else if (q == 'R') {
          reply({'?', 'R', 1});
        } else {
          reply({'e', '?'});
        }
      } else if (c == 'U') {
        if (i + 1 >= in_.size()) break;
        i += 2;
        reply({'U'});
      } else if (c == 'T') {
        if (i + 4 >= in_.size()) break;
        const unsigned w1 = (in_[i + 1] << 8) | in_[i + 2];
        const unsigned w2 = (in_[i + 3] << 8) | in_[i + 4];
        period_ = std::chrono::microseconds(static_cast<std::int64_t>(1e6 * w1 * w2 / 115200.0));
        i += 5;
        reply({'T'});
      } else if (c == 'G') {
        ++i;
        send_record('G');
      } else if (c == 'S') {
        ++i;
        streaming_ = true;
        ++stream_starts_;
        next_ = std::chrono::steady_clock::now();
      } else {
        ++i;
        reply({'e', '?'});
      }
    }
    in_.erase(in_.begin(), in_.begin() + static_cast<std::ptrdiff_t>(i));
  }

  void loop() {
    while (!stop_) {
      {
        const std::lock_guard lock(fd_mutex_);
        if (master_ >= 0 && !silent_) {
          std::uint8_t buf[256];
          const ssize_t n = ::read(master_, buf, sizeof buf);
          if (n > 0) in_.insert(in_.end(), buf, buf + n);
          answer();
          if (streaming_ && std::chrono::steady_clock::now() >= next_) {
            send_record('S');
            next_ += period_;
          }
        }
      }
      // Not a wait: the SIMULATED glove's line timing (it polls its line every 0.5 ms).
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
  }

  std::string link_;
  int sensors_;
  int master_ = -1, slave_ = -1;
  std::mutex fd_mutex_;  // master_/slave_ between the loop and plug/unplug
  mutable std::mutex mutex_;  // sent_, pending_noise_
  std::vector<std::vector<std::uint8_t>> sent_;
  std::vector<std::uint8_t> pending_noise_;
  std::vector<std::uint8_t> in_;
  std::uint64_t record_index_ = 0;
  bool streaming_ = false;
  std::atomic<int> stream_starts_{0};
  std::chrono::microseconds period_{10000};
  std::chrono::steady_clock::time_point next_{};
  std::atomic<std::size_t> cut_next_{0};
  std::atomic<bool> silent_{false}, glove_out_{false}, stop_{false};
  std::thread thread_;
};

}  // namespace teleop::testing
