#pragma once
// The one part of the camera tracker that needs OpenCV's videoio, behind an interface: the
// module libteleop_camera_videoio.so implements it with cv::VideoCapture and is loaded by
// FrameSource the first time a camera or a video is opened (dlopen). videoio brings about
// 230 shared libraries (FFmpeg, GStreamer, ...); linked into teleop-tracker they cost every
// start of it about 0.2 s of dynamic loading (0.5 s on a busy machine), camera or not.

#include <optional>
#include <string>

#include <opencv2/core.hpp>

namespace teleop::camera::detail {

class Capture {
 public:
  enum class Property { kFps, kWidth, kHeight, kPositionMs };

  virtual ~Capture() = default;
  /// FFmpeg, then OpenCV's own MJPG-in-AVI reader.
  virtual bool open_file(const std::string& path) = 0;
  /// V4L2 only: by `index` when given, else by the path `name`.
  virtual bool open_v4l2(const std::string& name, std::optional<int> index) = 0;
  virtual bool read(cv::Mat& out) = 0;
  virtual double get(Property p) = 0;
  virtual void release() = 0;
};

}  // namespace teleop::camera::detail

/// The module's one entry point: a new Capture (the caller owns it).
extern "C" teleop::camera::detail::Capture* teleop_camera_videoio_new();
