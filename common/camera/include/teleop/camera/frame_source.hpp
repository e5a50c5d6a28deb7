#pragma once
// Frames for the camera tracker (docs/camera-tracker.md), from OpenCV's VideoCapture:
//   - a V4L2 device (/dev/videoN, or its index N): frames as the camera delivers them. One
//     that stops delivering (unplugged, a read error) is logged once and opened again every
//     retry period until it is back, as teleop-tracker's dead-man switch is; meanwhile read()
//     says kAway and returns at once.
//   - a video file: its frames in order, then kEnd; fps() is the file's own rate, the caller
//     paces them.
// OpenCV's videoio is loaded (dlopen, libteleop_camera_videoio.so beside the executables'
// lib/ folder) when the first source is opened, not at the program's start.
// Single-threaded.

#include <cstdint>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace teleop::camera {

namespace detail {
class Capture;
}

struct Frame {
  cv::Mat bgr;
  std::int64_t stamp_ns = 0;   // CLOCK_REALTIME: when captured (a device's buffer stamp) or read
  bool capture_stamp = false;  // stamp_ns is the device's capture time, not the read time
};

class FrameSource {
 public:
  enum class Read { kFrame, kEnd, kAway };

  /// @throws teleop::Error naming the file when it is missing or no backend can decode it.
  static FrameSource open_file(const std::string& path);
  /// Opens nothing yet: the first read() does. `device`: a path or a decimal index.
  static FrameSource open_device(const std::string& device, std::int64_t retry_ns = 500'000'000);

  FrameSource(FrameSource&&) noexcept;
  FrameSource& operator=(FrameSource&&) noexcept;
  ~FrameSource();

  /// The next frame into `out`. `now_ns`: CLOCK_MONOTONIC (when a missing device is due).
  Read read(Frame& out, std::int64_t now_ns);
  /// The file's or the camera's rate as the backend reports it, Hz; 0 when it does not.
  double fps() const { return fps_; }
  const std::string& name() const { return name_; }
  bool is_file() const { return is_file_; }
  /// Frames read so far.
  std::uint64_t frames() const { return frames_; }

 private:
  FrameSource(std::string name, bool is_file, std::int64_t retry_ns);
  bool try_open_device(std::int64_t now_ns);

  std::string name_;
  bool is_file_ = false;
  std::int64_t retry_ns_ = 0;
  std::unique_ptr<detail::Capture> capture_;  // OpenCV videoio, from its module (capture.hpp)
  bool connected_ = false;
  std::string last_problem_;
  std::int64_t next_try_ns_ = 0;
  double fps_ = 0.0;
  std::uint64_t frames_ = 0;
};

}  // namespace teleop::camera
