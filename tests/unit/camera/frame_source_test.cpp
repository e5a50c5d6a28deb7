// The camera tracker's frames: a video file read frame by frame to its end at its own fps; a
// missing file, a folder and a file that is no video refused naming the file; a camera that is
// not there is away (not an error), and stays so without a frame.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <opencv2/videoio.hpp>
#include <string>

#include "teleop/camera/frame_source.hpp"
#include "teleop/camera/simulated_scene.hpp"
#include "teleop/core/error.hpp"
#include "teleop/core/time.hpp"

namespace teleop::camera {
namespace {

/// A fresh folder of this test.
std::string temp_dir() {
  std::string t = ::testing::TempDir() + "camera_frame_source_XXXXXX";
  if (::mkdtemp(t.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  return t;
}

std::string error_of(const std::string& path) {
  try {
    (void)FrameSource::open_file(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(FrameSource, AVideoFileToItsEndAtItsFps) {
  const std::string path = temp_dir() + "/v.avi";
  SceneConfig scene;
  scene.width = 320;
  scene.height = 240;
  {
    cv::VideoWriter w(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0,
                      cv::Size(scene.width, scene.height));
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < 12; ++i)
      w.write(render_scene(scene, BandPose{}, static_cast<std::uint64_t>(i)));
  }
  FrameSource s = FrameSource::open_file(path);
  EXPECT_TRUE(s.is_file());
  EXPECT_DOUBLE_EQ(s.fps(), 25.0);
  Frame f;
  for (int i = 0; i < 12; ++i) {
    const std::int64_t before = realtime_ns();
    ASSERT_EQ(s.read(f, monotonic_ns()), FrameSource::Read::kFrame) << "frame " << i;
    EXPECT_EQ(f.bgr.cols, 320);
    EXPECT_EQ(f.bgr.rows, 240);
    EXPECT_EQ(f.bgr.type(), CV_8UC3);
    EXPECT_FALSE(f.capture_stamp) << "a file's frames are stamped when read";
    EXPECT_GE(f.stamp_ns, before);
    EXPECT_LE(f.stamp_ns, realtime_ns());
  }
  EXPECT_EQ(s.read(f, monotonic_ns()), FrameSource::Read::kEnd);
  EXPECT_EQ(s.read(f, monotonic_ns()), FrameSource::Read::kEnd);
  EXPECT_EQ(s.frames(), 12u);
}

TEST(FrameSource, AMissingFolderOrNonVideoFileIsRefusedNamingIt) {
  const std::string dir = temp_dir();
  const std::string missing = dir + "/none.avi";
  std::string e = error_of(missing);
  EXPECT_NE(e.find(missing + ": cannot open the video (No such file or directory)"),
            std::string::npos)
      << e;
  e = error_of(dir);
  EXPECT_NE(e.find(dir + ": not a video file"), std::string::npos) << e;
  const std::string text = dir + "/text.avi";
  std::ofstream(text) << "not a video\n";
  e = error_of(text);
  EXPECT_NE(e.find(text + ": no OpenCV backend can decode it"), std::string::npos) << e;
}

TEST(FrameSource, ACameraThatIsNotThereIsAwayNotAnError) {
  for (const std::string device : {"/nonexistent/video99", "99"}) {
    FrameSource s = FrameSource::open_device(device);
    EXPECT_FALSE(s.is_file());
    Frame f;
    const std::int64_t now = monotonic_ns();
    EXPECT_EQ(s.read(f, now), FrameSource::Read::kAway) << device;
    EXPECT_EQ(s.read(f, now + 600'000'000), FrameSource::Read::kAway) << device;
    EXPECT_EQ(s.frames(), 0u);
  }
}

TEST(FrameSource, VideoInputIsLoadedOnlyWhenASourceOpensAndAMissingModuleIsNamed) {
  // OpenCV's videoio is a module of its own (capture.hpp): nothing of it is mapped before a
  // source opens. (Each test here runs in a process of its own.)
  auto videoio_mapped = [] {
    std::ifstream maps("/proc/self/maps");
    std::stringstream all;
    all << maps.rdbuf();
    return all.str().find("libteleop_camera_videoio.so") != std::string::npos;
  };
  EXPECT_FALSE(videoio_mapped());
  ::setenv("TELEOP_CAMERA_MODULE", "/nonexistent/libteleop_camera_videoio.so", 1);
  try {
    (void)FrameSource::open_device("99");
    ADD_FAILURE() << "a missing module was not noticed";
  } catch (const Error& ex) {
    const std::string e = ex.what();
    EXPECT_NE(e.find("cannot load OpenCV's video input, /nonexistent/libteleop_camera_videoio.so"),
              std::string::npos) << e;
  }
  ::unsetenv("TELEOP_CAMERA_MODULE");
  (void)FrameSource::open_device("99");
  EXPECT_TRUE(videoio_mapped());
}

}  // namespace
}  // namespace teleop::camera
