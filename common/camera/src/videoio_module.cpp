// libteleop_camera_videoio.so: the camera tracker's frames through OpenCV's VideoCapture
// (capture.hpp says why this is a module of its own).

#include <cstdlib>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/videoio.hpp>

#include "capture.hpp"

namespace teleop::camera::detail {
namespace {

class VideoCaptureCapture final : public Capture {
 public:
  VideoCaptureCapture() {
    // OpenCV logs every backend it tries and fails (GStreamer's pipeline, the image-sequence
    // reader, V4L2 by index) as warnings and errors of its own on stderr; the tracker reports
    // what matters in its own words, one line each. OPENCV_LOG_LEVEL, when set, still decides.
    static const bool quiet = [] {
      if (std::getenv("OPENCV_LOG_LEVEL") == nullptr) {
        cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
      }
      return true;
    }();
    (void)quiet;
  }
  bool open_file(const std::string& path) override {
    // Not CAP_ANY: that would also try GStreamer (whose plugin scan enumerates USB devices and
    // leaves allocations behind at exit) and the image-sequence reader (a file name with a
    // number in it is then read as a pattern).
    for (const int api : {cv::CAP_FFMPEG, cv::CAP_OPENCV_MJPEG}) {
      if (capture_.open(path, api) && capture_.isOpened()) return true;
    }
    return false;
  }
  bool open_v4l2(const std::string& name, std::optional<int> index) override {
    const bool opened = index ? capture_.open(*index, cv::CAP_V4L2) : capture_.open(name, cv::CAP_V4L2);
    return opened && capture_.isOpened();
  }
  bool read(cv::Mat& out) override { return capture_.read(out); }
  double get(Property p) override {
    switch (p) {
      case Property::kFps: return capture_.get(cv::CAP_PROP_FPS);
      case Property::kWidth: return capture_.get(cv::CAP_PROP_FRAME_WIDTH);
      case Property::kHeight: return capture_.get(cv::CAP_PROP_FRAME_HEIGHT);
      case Property::kPositionMs: return capture_.get(cv::CAP_PROP_POS_MSEC);
    }
    return 0.0;
  }
  void release() override { capture_.release(); }

 private:
  cv::VideoCapture capture_;
};

}  // namespace
}  // namespace teleop::camera::detail

extern "C" teleop::camera::detail::Capture* teleop_camera_videoio_new() {
  return new teleop::camera::detail::VideoCaptureCapture();
}
