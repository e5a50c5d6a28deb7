// teleop-tracker --source camera --video FILE, the real process over real Fast DDS: the test
// renders a video (MJPG in AVI, OpenCV's own encoder) of a SIMULATED red wrist band moving along
// a known 3-D trajectory over clutter, drawn with the pinhole model of the tracker's config (its
// apparent width shrinking with depth), hidden by an occluder for a stretch; the tracker plays
// it and a reader of the test's own takes teleop/wrist. Positions match the trajectory; during
// the occlusion deadman is false and the pose held; after it deadman is true again; the file's
// end ends the tracker. With a dead-man switch (a FIFO standing in for the input device, as in
// integration_deadman) deadman is the switch held and the band seen. A missing file is refused
// with exit code 2.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <linux/input.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstring>
#include <fstream>
#include <future>
#include <iterator>
#include <map>
#include <mutex>
#include <opencv2/videoio.hpp>
#include <vector>

#include "support/process.hpp"
#include "teleop/camera/simulated_scene.hpp"
#include "teleop/dds/participant.hpp"

namespace teleop::testing {
namespace {

using namespace std::chrono_literals;

constexpr double kFps = 30.0;
constexpr int kFrames = 180;  // 6 s of video, played at --speed 2: 3 s
constexpr double kLengthS = kFrames / kFps;

struct Received {
  Eigen::Vector3d position;
  bool deadman = false;
};

/// Camera frame to tracker frame as the config below says (translation [0.3, 0, 0.2],
/// rotation_rpy_deg [-90, 0, -90]), written out by hand: the camera looks along tracker x,
/// its x (right) is tracker -y, its y (down) is tracker -z.
Eigen::Vector3d to_tracker(const Eigen::Vector3d& p) {
  return Eigen::Vector3d(p.z(), -p.x(), -p.y()) + Eigen::Vector3d(0.3, 0.0, 0.2);
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

std::size_t count_lines_with(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (const std::string& line : lines_of(text)) n += line.find(needle) != std::string::npos;
  return n;
}

/// The test's video: `frames` (kFrames unless told) of the scripted band at kFps, MJPG in
/// AVI. Empty when OpenCV cannot write it.
std::string render_video(const camera::SceneConfig& scene, int frames = kFrames) {
  const std::string video = temp_path("band.avi");
  cv::VideoWriter writer(video, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), kFps,
                         cv::Size(scene.width, scene.height));
  if (!writer.isOpened()) return "";
  for (int i = 0; i < frames; ++i) {
    writer.write(camera::render_scene(scene, camera::scripted_band(i / kFps, kLengthS),
                                      static_cast<std::uint64_t>(i)));
  }
  return video;
}

/// The tracker's config matching the rendering (render_scene's defaults).
std::string write_config() {
  const std::string config = temp_path("camera_tracker.yaml");
  std::ofstream(config) << "source: camera\n"
                           "camera:\n"
                           "  hsv: {lo: [170, 120, 70], hi: [10, 255, 255]}\n"
                           "  intrinsics: {fx: 600, fy: 600, cx: 320, cy: 240}\n"
                           "  band_width_m: 0.08\n"
                           "  camera_to_tracker: {translation_m: [0.3, 0, 0.2], "
                           "rotation_rpy_deg: [-90, 0, -90]}\n"
                           "  orientation_wxyz: [0.7071068, 0, 0.7071068, 0]\n"
                           "  smoothing: 0\n";
  return config;
}

/// Every sample of teleop/wrist, by seq (one per frame, in order).
class WristLog {
 public:
  explicit WristLog(dds::Participant& participant)
      : reader_(participant, dds::kWrist, [this](const WristPose& s, const dds::SampleMeta&) {
          const std::lock_guard lock(mutex_);
          received_[s.header().seq()] = {
              {s.pose().position().x(), s.pose().position().y(), s.pose().position().z()},
              s.deadman()};
          orientation_ = Eigen::Quaterniond(s.pose().orientation().w(), s.pose().orientation().x(),
                                            s.pose().orientation().y(), s.pose().orientation().z());
        }) {}
  std::size_t size() const {
    const std::lock_guard lock(mutex_);
    return received_.size();
  }
  std::map<std::uint64_t, Received> samples() const {
    const std::lock_guard lock(mutex_);
    return received_;
  }
  Eigen::Quaterniond orientation() const {
    const std::lock_guard lock(mutex_);
    return orientation_;
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::uint64_t, Received> received_;
  Eigen::Quaterniond orientation_ = Eigen::Quaterniond::Identity();
  dds::Reader<WristPosePubSubType> reader_;
};

TEST(CameraTracker, TracksARenderedBandHoldsThroughAnOcclusionAndEndsWithTheFile) {
  const camera::SceneConfig scene;  // 640 x 480, fx = fy = 600, band 0.08 m: the config's
  const std::string video = render_video(scene);
  ASSERT_FALSE(video.empty()) << "OpenCV cannot write MJPG";
  const std::string config = write_config();

  TestDomain domain;
  dds::Participant participant({domain.id(), "", "camera-test"});
  WristLog wrist(participant);
  Process tracker("teleop-tracker", {"--domain", domain.str(), "--config", config, "--video", video,
                                     "--speed", "2", "--wait-readers", "1"});
  const auto code = tracker.wait(20s);
  ASSERT_TRUE(code.has_value()) << "still running after its 3 s video: " << tracker.stderr_text();
  EXPECT_EQ(*code, 0) << tracker.stderr_text();
  ASSERT_TRUE(eventually([&] { return wrist.size() == static_cast<std::size_t>(kFrames); }, 2s))
      << wrist.size() << " of " << kFrames << " samples: " << tracker.stderr_text();

  const std::map<std::uint64_t, Received> received = wrist.samples();
  EXPECT_EQ(received.rbegin()->first, static_cast<std::uint64_t>(kFrames - 1));
  EXPECT_TRUE(wrist.orientation().isApprox(Eigen::Quaterniond(0.7071068, 0, 0.7071068, 0), 1e-6))
      << "orientation: not the configured one";

  std::vector<double> errors_mm;
  int first_hidden = -1, last_hidden = -1;
  for (int i = 0; i < kFrames; ++i) {
    const camera::BandPose truth = camera::scripted_band(i / kFps, kLengthS);
    const Received& r = received.at(static_cast<std::uint64_t>(i));
    if (truth.occluded) {
      if (first_hidden < 0) first_hidden = i;
      last_hidden = i;
      EXPECT_FALSE(r.deadman) << "frame " << i << ": the band is hidden, deadman true";
      // Held: exactly the pose of the last frame before the occlusion.
      EXPECT_EQ(r.position, received.at(static_cast<std::uint64_t>(first_hidden - 1)).position)
          << "frame " << i << ": the pose moved while the band was hidden";
      continue;
    }
    EXPECT_TRUE(r.deadman) << "frame " << i << ": the band is in view, deadman false";
    errors_mm.push_back(1000.0 * (r.position - to_tracker(truth.position)).norm());
  }
  ASSERT_GT(first_hidden, 0);
  ASSERT_LT(last_hidden, kFrames - 1);
  ASSERT_GT(errors_mm.size(), 100u);
  const double p50 = percentile(errors_mm, 0.5), p99 = percentile(errors_mm, 0.99);
  std::printf("position error over %zu frames: p50 %.2f mm, p99 %.2f mm, max %.2f mm\n",
              errors_mm.size(), p50, p99, *std::max_element(errors_mm.begin(), errors_mm.end()));
  // The error budget is the width's: Z = fx W / w, so dZ = Z dw / w = Z^2 dw / (fx W). At the
  // trajectory's farthest, Z = 0.6 m, the band is 80 px wide and one pixel of width is 7.5 mm
  // of depth; an edge pixel partly covered is in the mask or not by its colour mix, and MJPG's
  // chroma subsampling blurs the edges by another pixel, so up to 2 px: 15 mm. The centroid's
  // half pixel is under 0.5 mm laterally. p50 stays well under the one-pixel 7.5 mm.
  EXPECT_LT(p99, 15.0);
  EXPECT_LT(p50, 7.5);

  const std::string log = tracker.stderr_text();
  EXPECT_EQ(count_lines_with(log, "band lost"), 1u) << log;
  EXPECT_EQ(count_lines_with(log, "band found"), 2u) << log;  // the first frame, and after
  EXPECT_NE(log.find("camera: 180 frames, the band seen in " +
                     std::to_string(kFrames - (last_hidden - first_hidden + 1))),
            std::string::npos)
      << log;
}

TEST(CameraTracker, WithADeadManSwitchDeadmanIsTheSwitchHeldAndTheBandSeen) {
  // A write to a FIFO whose reader went away raises SIGPIPE; this test wants the error code.
  std::signal(SIGPIPE, SIG_IGN);
  const camera::SceneConfig scene;
  const std::string video = render_video(scene);
  ASSERT_FALSE(video.empty()) << "OpenCV cannot write MJPG";
  const std::string config = write_config();
  // A FIFO stands in for the input device, as in integration_deadman.
  const std::string fifo = temp_path("pedal");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0) << fifo << ": " << std::strerror(errno);

  TestDomain domain;
  dds::Participant participant({domain.id(), "", "camera-deadman-test"});
  WristLog wrist(participant);
  Process tracker("teleop-tracker",
                  {"--domain", domain.str(), "--config", config, "--video", video, "--speed", "2",
                   "--wait-readers", "1", "--deadman", "evdev:" + fifo + ":KEY_SPACE"});
  // The tracker opens the device before its first frame; the open of the write end completes
  // then, and the switch is pressed at once and held to the end.
  auto opening = std::async(std::launch::async, [&] { return ::open(fifo.c_str(), O_WRONLY); });
  ASSERT_EQ(opening.wait_for(scaled(5000ms)), std::future_status::ready)
      << "the tracker never opened " << fifo << ": " << tracker.stderr_text();
  const int device = opening.get();
  ASSERT_GE(device, 0) << std::strerror(errno);
  input_event press{};
  press.type = EV_KEY;
  press.code = KEY_SPACE;
  press.value = 1;
  ASSERT_EQ(::write(device, &press, sizeof press), static_cast<ssize_t>(sizeof press));

  const auto code = tracker.wait(20s);
  ::close(device);
  ASSERT_TRUE(code.has_value()) << "still running after its 3 s video: " << tracker.stderr_text();
  EXPECT_EQ(*code, 0) << tracker.stderr_text();
  ASSERT_TRUE(eventually([&] { return wrist.size() == static_cast<std::size_t>(kFrames); }, 2s))
      << wrist.size() << " of " << kFrames << " samples: " << tracker.stderr_text();

  // Held all along (but perhaps for the first few frames, read before the press was written):
  // deadman is the band seen. Hidden: false, the switch notwithstanding.
  const std::map<std::uint64_t, Received> received = wrist.samples();
  int engaged_before = 0, hidden = 0, engaged_after = 0, seen_after = 0;
  bool occlusion_passed = false;
  for (int i = 0; i < kFrames; ++i) {
    const bool occluded = camera::scripted_band(i / kFps, kLengthS).occluded;
    const bool deadman = received.at(static_cast<std::uint64_t>(i)).deadman;
    if (occluded) {
      occlusion_passed = true;
      ++hidden;
      EXPECT_FALSE(deadman) << "frame " << i << ": the band is hidden, deadman true";
    } else if (!occlusion_passed) {
      engaged_before += deadman;
    } else {
      ++seen_after;
      engaged_after += deadman;
    }
  }
  ASSERT_GT(hidden, 0);
  EXPECT_GT(engaged_before, 30) << "the press never engaged before the occlusion";
  EXPECT_EQ(engaged_after, seen_after) << "switch held and band seen, yet deadman false";
}

TEST(CameraTracker, WithoutTheSwitchPressedDeadmanStaysFalse) {
  const camera::SceneConfig scene;
  const std::string video = render_video(scene);
  ASSERT_FALSE(video.empty()) << "OpenCV cannot write MJPG";
  const std::string fifo = temp_path("pedal");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0) << fifo << ": " << std::strerror(errno);
  TestDomain domain;
  dds::Participant participant({domain.id(), "", "camera-deadman-test"});
  WristLog wrist(participant);
  // No writer ever: the device is not there, the switch released, the band seen or not.
  Process tracker("teleop-tracker", {"--domain", domain.str(), "--config", write_config(),
                                     "--video", video, "--speed", "4", "--wait-readers", "1",
                                     "--deadman", "evdev:" + fifo + ":KEY_SPACE"});
  const auto code = tracker.wait(20s);
  ASSERT_TRUE(code.has_value()) << tracker.stderr_text();
  EXPECT_EQ(*code, 0) << tracker.stderr_text();
  ASSERT_TRUE(eventually([&] { return wrist.size() == static_cast<std::size_t>(kFrames); }, 2s))
      << wrist.size() << " of " << kFrames << " samples: " << tracker.stderr_text();
  for (const auto& [seq, r] : wrist.samples()) {
    EXPECT_FALSE(r.deadman) << "frame " << seq << ": deadman true without the switch";
  }
  EXPECT_EQ(count_lines_with(tracker.stderr_text(), "band found"), 2u) << tracker.stderr_text();
}

TEST(CameraTracker, AMissingVideoIsRefusedNamingIt) {
  const std::string missing = temp_path("no-such-video.avi");
  TestDomain domain;
  Process tracker("teleop-tracker", {"--domain", domain.str(), "--video", missing});
  const auto code = tracker.wait(10s);
  ASSERT_TRUE(code.has_value()) << "still running without its video";
  EXPECT_EQ(*code, 2) << tracker.stderr_text();
  const auto lines = lines_of(tracker.stderr_text());
  ASSERT_EQ(lines.size(), 1u) << tracker.stderr_text();
  for (const std::string& needle :
       {std::string("--video"), "got " + missing, std::string("No such file or directory")}) {
    EXPECT_NE(lines[0].find(needle), std::string::npos) << "'" << needle << "' not in " << lines[0];
  }
}

TEST(CameraTracker, AVideoThatIsNoVideoIsRefusedNamingTheConfigKey) {
  const std::string text = temp_path("not-a-video.avi");
  std::ofstream(text) << "this is text\n";
  const std::string config = temp_path("tracker.yaml");
  std::ofstream(config) << "source: camera\nvideo: " << text << "\n";
  TestDomain domain;
  Process tracker("teleop-tracker", {"--domain", domain.str(), "--config", config});
  const auto code = tracker.wait(10s);
  ASSERT_TRUE(code.has_value()) << "still running on a text file";
  EXPECT_EQ(*code, 2) << tracker.stderr_text();
  const auto lines = lines_of(tracker.stderr_text());
  ASSERT_EQ(lines.size(), 1u) << tracker.stderr_text();
  EXPECT_NE(lines[0].find(config + ": video: got " + text), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("no OpenCV backend can decode it"), std::string::npos) << lines[0];
}

TEST(CameraTracker, AVideoOfWhichNoFrameDecodesIsAnEmptyInputAndExits1) {
  // An AVI whose container and index are whole but whose frames hold no JPEG: the data of
  // every video chunk ("00dc") of its movi list zeroed.
  constexpr int kShort = 10;  // a third of a second: enough frames, seconds of test
  const camera::SceneConfig scene;
  const std::string video = render_video(scene, kShort);
  if (video.empty()) GTEST_SKIP() << "this OpenCV cannot write MJPG";
  std::string bytes;
  {
    std::ifstream in(video, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const auto u32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, bytes.data() + at, sizeof v);  // RIFF is little-endian, as this host
    return static_cast<std::size_t>(v);
  };
  const std::size_t movi = bytes.find("movi");
  const std::size_t idx1 = bytes.find("idx1");
  ASSERT_NE(movi, std::string::npos);
  std::size_t zeroed = 0;
  for (std::size_t at = movi + 4; at + 8 <= bytes.size() && at < idx1;) {
    const std::string id = bytes.substr(at, 4);
    if (id == "LIST") {  // a sub-list (rec): its chunks follow its type
      at += 12;
      continue;
    }
    const std::size_t size = u32(at + 4);
    ASSERT_LE(at + 8 + size, bytes.size()) << "a chunk beyond the file at " << at;
    if (id.substr(2) == "dc") {
      std::fill_n(bytes.begin() + static_cast<std::ptrdiff_t>(at + 8), size, '\0');
      ++zeroed;
    }
    at += 8 + size + (size & 1);
  }
  ASSERT_EQ(zeroed, static_cast<std::size_t>(kShort));
  const std::string undecodable = temp_path("undecodable.avi");
  std::ofstream(undecodable, std::ios::binary) << bytes;
  TestDomain domain;
  Process tracker("teleop-tracker", {"--domain", domain.str(), "--video", undecodable});
  const auto code = tracker.wait(30s);
  ASSERT_TRUE(code.has_value()) << "still running on an undecodable video";
  if (*code == 2) {
    GTEST_SKIP() << "this OpenCV refuses the broken file at open (exit 2, also not 0): "
                 << tracker.stderr_text();
  }
  EXPECT_EQ(*code, 1) << tracker.stderr_text();
  EXPECT_NE(tracker.stderr_text().find(undecodable + ": no frame of the video could be decoded"),
            std::string::npos)
      << tracker.stderr_text();
}

TEST(CameraTracker, ARateIsRefusedTheFrameRateSetsIt) {
  TestDomain domain;
  Process tracker("teleop-tracker",
                  {"--domain", domain.str(), "--video", temp_path("any.avi"), "--rate", "100"});
  const auto code = tracker.wait(10s);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 2) << tracker.stderr_text();
  EXPECT_NE(tracker.stderr_text().find("--rate: got 100.000000 with --source camera"),
            std::string::npos)
      << tracker.stderr_text();
}

}  // namespace
}  // namespace teleop::testing
