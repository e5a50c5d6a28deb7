#include "teleop/deadman/evdev_switch.hpp"

#include <fcntl.h>
#include <linux/input.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "teleop/core/format.hpp"
#include "teleop/core/log.hpp"

namespace teleop::deadman {
namespace {

/// One bit per key code, as EVIOCGKEY and EVIOCGBIT(EV_KEY, ...) fill it.
using KeyBits = std::array<unsigned char, kMaxKeyCode / 8 + 1>;

bool bit(const KeyBits& bits, std::uint16_t code) {
  return ((bits[code / 8] >> (code % 8)) & 1u) != 0;
}

}  // namespace

EvdevSwitch::EvdevSwitch(Spec spec, std::int64_t retry_ns)
    : spec_(std::move(spec)), retry_ns_(retry_ns), key_(spec_.code) {}

EvdevSwitch::~EvdevSwitch() { close_device(); }

void EvdevSwitch::poll(std::int64_t now_ns) {
  if (fd_ < 0) {
    if (now_ns >= next_check_ns_) try_open(now_ns);
    return;
  }
  if (!read_available()) return;
  if (now_ns < next_check_ns_) return;
  next_check_ns_ = now_ns + retry_ns_;
  // An evdev node vanishes with its device (reads then fail with ENODEV), but a path can also
  // be removed or replaced while the old file stays open and silent: a FIFO's, or a node udev
  // recreated for a device plugged in again. Either way the open file is no longer the device.
  struct stat st {};
  if (::stat(spec_.path.c_str(), &st) != 0) {
    lose(std::string("removed (") + std::strerror(errno) + ")");
  } else if (st.st_dev != dev_ || st.st_ino != ino_) {
    lose("replaced by another file");
  }
}

void EvdevSwitch::try_open(std::int64_t now_ns) {
  next_check_ns_ = now_ns + retry_ns_;
  // O_NONBLOCK: the publishing loop reads what is there and goes on. No EVIOCGRAB: grabbing
  // would take the key from every other reader (a keyboard's space bar would stop typing in
  // the lab's terminals, the desktop would lose a pedal bound to something else), and a
  // tracker killed while grabbing leaves nothing behind only because the kernel ungrabs on
  // close; the switch only needs to see the key, not to own it.
  const int fd = ::open(spec_.path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    const int error = errno;
    std::string why = std::string("cannot be opened (") + std::strerror(error) + ")";
    if (error == EACCES) why += "; the input group or a udev rule gives access: docs/deadman.md";
    lose(why);
    return;
  }
  fd_ = fd;
  struct stat st {};
  if (::fstat(fd_, &st) == 0) {
    dev_ = st.st_dev;
    ino_ = st.st_ino;
  }
  KeyBits keys{};
  if (::ioctl(fd_, EVIOCGBIT(EV_KEY, sizeof keys), keys.data()) >= 0 && !bit(keys, spec_.code)) {
    log::warn("dead-man switch: ", spec_.path, " reports no ", key_name(spec_.code),
              " (evtest lists its keys): the switch may never engage");
  }
  read_key_state();
  // A FIFO without a writer opens and then reads end of file at once: that is a device not
  // there yet, not one that came and went, and not a reopening. A device that gives records
  // and ends within this first read (a writer that wrote and closed) was there: its opening
  // counts, though it is already lost again.
  read_bytes_ = 0;
  const bool open_now = read_available();
  if (!open_now && read_bytes_ == 0) return;
  if (ever_connected_) ++reopenings_;
  ever_connected_ = true;
  if (!open_now) return;
  connected_ = true;
  last_problem_.clear();
  log::info("dead-man switch: ", spec_.path, reopenings_ > 0 ? " is back" : " open", ", ",
            key_name(spec_.code), key_.held() ? " held" : " released");
}

bool EvdevSwitch::read_available() {
  std::array<unsigned char, 64 * RecordDecoder::kRecordSize> buffer{};
  // Bounded: a writer flooding the device cannot keep the publishing loop here; the rest is
  // read at the next sample.
  for (int i = 0; i < 64; ++i) {
    const ssize_t n = ::read(fd_, buffer.data(), buffer.size());
    if (n > 0) {
      read_bytes_ += static_cast<std::uint64_t>(n);
      decoder_.feed(buffer.data(), static_cast<std::size_t>(n), [this](const input_event& e) {
        if (key_.apply(e) == Effect::kOverflow) read_key_state();
      });
      continue;
    }
    if (n == 0) {
      // At open, end of file at once is a FIFO without a writer: a device not there yet, the
      // same state as the loss or absence already logged.
      if (connected_) {
        lose("ended (end of file)");
      } else {
        lose(last_problem_.empty() ? "ended at once (a FIFO without a writer, or a file)"
                                   : last_problem_);
      }
      return false;
    }
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return true;
    lose(std::string("read failed (") + std::strerror(errno) + ")");
    return false;
  }
  return true;
}

void EvdevSwitch::read_key_state() {
  // A pedal already held when the tracker starts (or when the device comes back) counts as
  // held. A pipe or a regular file has no such state (ENOTTY): released until a press.
  KeyBits state{};
  if (::ioctl(fd_, EVIOCGKEY(sizeof state), state.data()) >= 0) {
    key_.set(bit(state, spec_.code));
  } else {
    key_.set(false);
  }
}

void EvdevSwitch::close_device() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void EvdevSwitch::lose(const std::string& why) {
  key_.counters().dropped_bytes += decoder_.reset();
  close_device();
  key_.set(false);
  // Logged once per loss (and again only if the reason changes while it is gone), however
  // many retries: a pedal unplugged for an hour is one line, not 7200.
  if (connected_ || why != last_problem_) {
    log::warn("dead-man switch: ", spec_.path, " ", why, ": released; trying again every ",
              format_double(static_cast<double>(retry_ns_) * 1e-9), " s");
  }
  connected_ = false;
  last_problem_ = why;
}

std::string EvdevSwitch::summary() const {
  const Counters& c = key_.counters();
  return log::concat(key_name(spec_.code), ": ", c.presses, " presses, ", c.releases, " releases, ",
                     c.repeats, " autorepeats; ", c.ignored, " other events ignored, ", c.garbled,
                     " garbled records, ", c.dropped_bytes,
                     " bytes of incomplete records dropped, ", c.overflows,
                     " kernel buffer overflows; ", reopenings_, " reopenings");
}

}  // namespace teleop::deadman
