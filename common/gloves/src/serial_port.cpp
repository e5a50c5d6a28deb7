#include "teleop/gloves/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "teleop/core/error.hpp"
#include "teleop/core/time.hpp"

namespace teleop::gloves {
namespace {

speed_t speed_of(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    default: return B0;
  }
}

}  // namespace

bool supported_baud(int baud) { return speed_of(baud) != B0; }

SerialPort::SerialPort(const std::string& path, int baud) : path_(path) {
  if (!supported_baud(baud)) {
    throw ResourceError(path + ": baud rate " + std::to_string(baud) +
                        " (expected 9600, 19200, 38400, 57600, 115200 or 230400)");
  }
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    const int e = errno;
    std::string why = std::strerror(e);
    if (e == EACCES) why += " (is this user in the dialout group?)";
    if (e == EBUSY) why += " (another program opened it for itself)";
    throw ResourceError(path + ": cannot open: " + why);
  }
  termios t{};
  if (::tcgetattr(fd_, &t) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd_);
    fd_ = -1;
    throw ResourceError(path + ": not a serial port (" + why + ")");
  }
  // One reader a port: two would split the glove's bytes between them, each seeing records
  // cut short. The lock is the one other serial programs take (flock on the device, e.g.
  // picocom's); TIOCEXCL also keeps out programs that take none (root passes it anyway).
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    throw ResourceError(e == EWOULDBLOCK
                            ? path + ": in use: another program holds its lock (one reader a glove)"
                            : path + ": cannot lock: " + std::strerror(e));
  }
  ::ioctl(fd_, TIOCEXCL);
  ::cfmakeraw(&t);
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS | CSIZE);
  t.c_cflag |= CS8 | CLOCAL | CREAD;
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  ::cfsetispeed(&t, speed_of(baud));
  ::cfsetospeed(&t, speed_of(baud));
  if (::tcsetattr(fd_, TCSANOW, &t) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd_);
    fd_ = -1;
    throw ResourceError(path + ": cannot set raw mode at " + std::to_string(baud) + " baud (" +
                        why + ")");
  }
  ::tcflush(fd_, TCIOFLUSH);
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

SerialPort::ReadResult SerialPort::read(std::vector<std::uint8_t>& out, int timeout_ms) {
  pollfd p{fd_, POLLIN, 0};
  const int n = ::poll(&p, 1, timeout_ms);
  if (n < 0) {
    if (errno == EINTR) return ReadResult::kTimeout;
    last_error_ = std::strerror(errno);
    return ReadResult::kGone;
  }
  if (n == 0) return ReadResult::kTimeout;
  if ((p.revents & (POLLERR | POLLNVAL)) != 0) {
    last_error_ = "the device reported an error";
    return ReadResult::kGone;
  }
  std::uint8_t buf[256];
  const ssize_t got = ::read(fd_, buf, sizeof buf);
  if (got > 0) {
    out.insert(out.end(), buf, buf + got);
    return ReadResult::kData;
  }
  if (got < 0 && (errno == EAGAIN || errno == EINTR)) return ReadResult::kTimeout;
  // 0 bytes after poll said readable, or EIO/ENODEV: the other end is gone (a USB adapter
  // unplugged, the master side of a pseudo-terminal closed).
  last_error_ = got == 0 ? "end of file (hung up)" : std::strerror(errno);
  return ReadResult::kGone;
}

bool SerialPort::write(std::span<const std::uint8_t> bytes, int timeout_ms) {
  const std::int64_t deadline = monotonic_ns() + static_cast<std::int64_t>(timeout_ms) * 1000000;
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EINTR) {
      last_error_ = std::strerror(errno);
      return false;
    }
    const std::int64_t left_ms = (deadline - monotonic_ns()) / 1000000;
    if (left_ms <= 0) {
      last_error_ = "the device took no bytes for " + std::to_string(timeout_ms) + " ms";
      return false;
    }
    pollfd p{fd_, POLLOUT, 0};
    (void)::poll(&p, 1, static_cast<int>(left_ms));
  }
  return true;
}

void SerialPort::flush_input() { ::tcflush(fd_, TCIFLUSH); }

}  // namespace teleop::gloves
