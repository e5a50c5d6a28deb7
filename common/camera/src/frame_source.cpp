#include "teleop/camera/frame_source.hpp"

#include <dlfcn.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <utility>

#include "teleop/core/error.hpp"
#include "teleop/core/log.hpp"
#include "teleop/core/time.hpp"

#include "capture.hpp"

namespace teleop::camera {
namespace {

std::optional<int> device_index(const std::string& device) {
  int index = 0;
  const char* end = device.data() + device.size();
  const auto [ptr, ec] = std::from_chars(device.data(), end, index);
  if (ec != std::errc() || ptr != end || device.empty()) return std::nullopt;
  return index;
}

constexpr const char* kModule = "libteleop_camera_videoio.so";

/// Where the module is: $TELEOP_CAMERA_MODULE when set, else lib/ beside the executable's
/// folder (build/bin -> build/lib; prefix/bin -> prefix/lib), else this build's lib/.
std::string module_path() {
  if (const char* env = std::getenv("TELEOP_CAMERA_MODULE"); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (const char* up : {"../lib", "../../lib"}) {
      const std::filesystem::path candidate = exe.parent_path() / up / kModule;
      if (::access(candidate.c_str(), R_OK) == 0) return candidate.lexically_normal().string();
    }
  }
  return std::string(TELEOP_CAMERA_MODULE_DIR) + "/" + kModule;
}

/// A new capture of the module, loaded the first time.
/// @throws teleop::Error naming the module and why it did not load.
std::unique_ptr<detail::Capture> new_capture() {
  using Factory = detail::Capture* (*)();
  static const Factory factory = []() -> Factory {
    const std::string path = module_path();
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* why = ::dlerror();
      throw Error("camera: cannot load OpenCV's video input, " + path + ": " +
                  (why != nullptr ? why : "unknown error") +
                  " (it is built with the tracker; deploy/setup.sh installs libopencv-videoio-dev)");
    }
    void* symbol = ::dlsym(handle, "teleop_camera_videoio_new");
    if (symbol == nullptr) throw Error("camera: " + path + ": no teleop_camera_videoio_new in it");
    Factory f = nullptr;
    std::memcpy(&f, &symbol, sizeof f);
    return f;
  }();
  return std::unique_ptr<detail::Capture>(factory());
}

double reported_fps(detail::Capture& c) {
  const double fps = c.get(detail::Capture::Property::kFps);
  return std::isfinite(fps) && fps > 0.0 && fps < 10000.0 ? fps : 0.0;
}

}  // namespace

FrameSource::FrameSource(std::string name, bool is_file, std::int64_t retry_ns)
    : name_(std::move(name)),
      is_file_(is_file),
      retry_ns_(retry_ns),
      capture_(new_capture()) {}
FrameSource::FrameSource(FrameSource&&) noexcept = default;
FrameSource& FrameSource::operator=(FrameSource&&) noexcept = default;
FrameSource::~FrameSource() = default;

FrameSource FrameSource::open_file(const std::string& path) {
  // VideoCapture says only "false" for a missing file, a directory and an undecodable one
  // alike; the first two are worth naming.
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    throw Error(path + ": cannot open the video (" + std::strerror(errno) + ")");
  }
  if (!S_ISREG(st.st_mode)) throw Error(path + ": not a video file (not a regular file)");
  FrameSource s(path, true, 0);
  const bool opened = s.capture_->open_file(path);
  if (!opened) {
    throw Error(path +
                ": no OpenCV backend can decode it (expected a video file: what FFmpeg "
                "reads, AVI/MJPG, MP4/H.264, ...)");
  }
  s.connected_ = true;
  s.fps_ = reported_fps(*s.capture_);
  return s;
}

FrameSource FrameSource::open_device(const std::string& device, std::int64_t retry_ns) {
  return FrameSource(device, false, retry_ns);
}

bool FrameSource::try_open_device(std::int64_t now_ns) {
  next_try_ns_ = now_ns + retry_ns_;
  const std::optional<int> index = device_index(name_);
  // V4L2 only: a path that is no camera must not be tried as a file or a stream URL.
  if (capture_->open_v4l2(name_, index)) {
    fps_ = reported_fps(*capture_);
    return true;
  }
  capture_->release();
  std::string why = "cannot be opened as a V4L2 camera";
  struct stat st {};
  if (!index && ::stat(name_.c_str(), &st) != 0)
    why += std::string(" (") + std::strerror(errno) + ")";
  if (why != last_problem_) {
    log::warn("camera ", name_, ": ", why, "; trying again every ",
              static_cast<double>(retry_ns_) * 1e-9, " s");
    last_problem_ = why;
  }
  return false;
}

FrameSource::Read FrameSource::read(Frame& out, std::int64_t now_ns) {
  if (is_file_) {
    if (!capture_->read(out.bgr) || out.bgr.empty()) return Read::kEnd;
    out.stamp_ns = realtime_ns();
    out.capture_stamp = false;
    ++frames_;
    return Read::kFrame;
  }
  if (!connected_) {
    if (now_ns < next_try_ns_ || !try_open_device(now_ns)) return Read::kAway;
    connected_ = true;
    log::info("camera ", name_, (last_problem_.empty() ? " open" : " is back"), " (",
              capture_->get(detail::Capture::Property::kWidth), "x",
              capture_->get(detail::Capture::Property::kHeight), " at ", fps_, " Hz as reported)");
    last_problem_.clear();
  }
  if (!capture_->read(out.bgr) || out.bgr.empty()) {
    log::warn("camera ", name_,
              ": stopped delivering frames (unplugged or a read error); "
              "trying again every ",
              static_cast<double>(retry_ns_) * 1e-9, " s");
    last_problem_ = "stopped delivering frames";
    capture_->release();
    connected_ = false;
    next_try_ns_ = now_ns + retry_ns_;
    return Read::kAway;
  }
  const std::int64_t read_mono = monotonic_ns();
  const std::int64_t read_real = realtime_ns();
  out.stamp_ns = read_real;
  out.capture_stamp = false;
  // V4L2 gives the buffer's capture time, CLOCK_MONOTONIC in ms, as the position. Taken when
  // it is plausibly that (within a second before the read), moved onto CLOCK_REALTIME.
  const double pos_ms = capture_->get(detail::Capture::Property::kPositionMs);
  if (std::isfinite(pos_ms) && pos_ms > 0.0) {
    const auto captured_mono = static_cast<std::int64_t>(pos_ms * 1e6);
    const std::int64_t age = read_mono - captured_mono;
    if (age >= 0 && age < kNsPerS) {
      out.stamp_ns = read_real - age;
      out.capture_stamp = true;
    }
  }
  ++frames_;
  return Read::kFrame;
}

}  // namespace teleop::camera
