// EvdevSwitch on a named FIFO standing in for the input device: events written in pieces,
// the writer closing (the device gone) releases at once, the path reopened only when the retry
// is due, a removed path and a missing one, an incomplete record at the end counted.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>

#include "teleop/deadman/evdev_switch.hpp"

namespace teleop::deadman {
namespace {

constexpr std::int64_t kRetryNs = 500'000'000;

input_event event(std::uint16_t type, std::uint16_t code, std::int32_t value) {
  input_event e{};
  e.type = type;
  e.code = code;
  e.value = value;
  return e;
}

class Fifo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("teleop_deadman_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / "pedal").string();
    ASSERT_EQ(mkfifo(path_.c_str(), 0600), 0) << std::strerror(errno);
  }
  void TearDown() override {
    if (writer_ >= 0) close(writer_);
    std::filesystem::remove_all(dir_);
  }
  Spec spec() const { return Spec{path_, KEY_SPACE, "KEY_SPACE"}; }

  /// Opens the FIFO's write end; a writer cannot open without a reader, so a reader of the
  /// test's own holds it open meanwhile (and is closed: it never reads, the switch does).
  void open_writer() {
    const int reader = open(path_.c_str(), O_RDONLY | O_NONBLOCK);
    ASSERT_GE(reader, 0) << std::strerror(errno);
    writer_ = open(path_.c_str(), O_WRONLY | O_NONBLOCK);
    ASSERT_GE(writer_, 0) << std::strerror(errno);
    close(reader);
  }
  void close_writer() {
    close(writer_);
    writer_ = -1;
  }
  void write_bytes(const void* data, std::size_t size) {
    ASSERT_EQ(write(writer_, data, size), static_cast<ssize_t>(size)) << std::strerror(errno);
  }
  void write_event(const input_event& e) { write_bytes(&e, sizeof e); }

  std::filesystem::path dir_;
  std::string path_;
  int writer_ = -1;
};

TEST_F(Fifo, FollowsTheKeyInPiecesAndReleasesWhenTheWriterCloses) {
  open_writer();
  EvdevSwitch sw(spec(), kRetryNs);
  sw.poll(0);
  ASSERT_TRUE(sw.connected());
  EXPECT_FALSE(sw.held()) << "a FIFO has no key state to read: released until a press";

  const input_event press = event(EV_KEY, KEY_SPACE, 1);
  write_bytes(&press, 10);
  sw.poll(1);
  EXPECT_FALSE(sw.held()) << "held on ten bytes of a record";
  write_bytes(reinterpret_cast<const char*>(&press) + 10, sizeof press - 10);
  sw.poll(2);
  EXPECT_TRUE(sw.held());
  EXPECT_TRUE(sw.take());

  write_event(event(EV_KEY, KEY_A, 0));
  sw.poll(3);
  EXPECT_TRUE(sw.take()) << "another key's release released the switch";

  write_event(event(EV_KEY, KEY_SPACE, 2));
  write_bytes(&press, 5);  // an incomplete record, then the device goes away
  close_writer();
  sw.poll(4);
  EXPECT_FALSE(sw.connected());
  EXPECT_FALSE(sw.held());
  EXPECT_FALSE(sw.take());
  EXPECT_EQ(sw.counters().presses, 1u);
  EXPECT_EQ(sw.counters().repeats, 1u);
  EXPECT_EQ(sw.counters().ignored, 1u);
  EXPECT_EQ(sw.counters().dropped_bytes, 5u);
}

TEST_F(Fifo, IsOpenedAgainWhenTheRetryIsDueAndResumes) {
  EvdevSwitch sw(spec(), kRetryNs);
  sw.poll(0);
  EXPECT_FALSE(sw.connected()) << "a FIFO without a writer is a device not there yet";
  open_writer();
  sw.poll(kRetryNs - 1);
  EXPECT_FALSE(sw.connected()) << "reopened before the retry was due";
  sw.poll(kRetryNs);
  ASSERT_TRUE(sw.connected());
  write_event(event(EV_KEY, KEY_SPACE, 1));
  sw.poll(kRetryNs + 1);
  EXPECT_TRUE(sw.take());
  write_event(event(EV_KEY, KEY_SPACE, 0));
  sw.poll(kRetryNs + 2);
  EXPECT_FALSE(sw.take());
}

TEST_F(Fifo, ARemovedPathIsADeviceGoneThoughItsWriterStaysOpen) {
  open_writer();
  EvdevSwitch sw(spec(), kRetryNs);
  sw.poll(0);
  ASSERT_TRUE(sw.connected());
  write_event(event(EV_KEY, KEY_SPACE, 1));
  sw.poll(1);
  ASSERT_TRUE(sw.held());
  ASSERT_EQ(unlink(path_.c_str()), 0);
  sw.poll(kRetryNs);  // the path is checked every retry period
  EXPECT_FALSE(sw.connected());
  EXPECT_FALSE(sw.held());
  EXPECT_FALSE(sw.take());
}

TEST_F(Fifo, AMissingPathIsTriedAgainUntilItExists) {
  ASSERT_EQ(unlink(path_.c_str()), 0);
  EvdevSwitch sw(spec(), kRetryNs);
  sw.poll(0);
  EXPECT_FALSE(sw.connected());
  ASSERT_EQ(mkfifo(path_.c_str(), 0600), 0);
  open_writer();
  sw.poll(kRetryNs);
  EXPECT_TRUE(sw.connected());
}

TEST_F(Fifo, CountsEachReopeningOfTheDeviceAndNoRetryThatFoundItAbsent) {
  open_writer();
  EvdevSwitch sw(spec(), kRetryNs);
  sw.poll(0);
  ASSERT_TRUE(sw.connected());
  close_writer();
  sw.poll(1);
  ASSERT_FALSE(sw.connected());
  // Retries with no writer: the FIFO opens and ends at once, a device still away.
  sw.poll(kRetryNs);
  sw.poll(2 * kRetryNs);
  EXPECT_EQ(sw.reopenings(), 0u) << "a retry that found no device counted as a reopening";
  // Back for good: one reopening.
  open_writer();
  sw.poll(3 * kRetryNs);
  ASSERT_TRUE(sw.connected());
  EXPECT_EQ(sw.reopenings(), 1u);
  // Gone, then back just long enough to send a press and a release before the retry: the
  // device was opened again and read, though it ended within that read.
  close_writer();
  sw.poll(3 * kRetryNs + 1);
  ASSERT_FALSE(sw.connected());
  // A reader of the test's own keeps the FIFO's buffer until the switch has opened it.
  const int holder = open(path_.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(holder, 0) << std::strerror(errno);
  writer_ = open(path_.c_str(), O_WRONLY | O_NONBLOCK);
  ASSERT_GE(writer_, 0) << std::strerror(errno);
  write_event(event(EV_KEY, KEY_SPACE, 1));
  write_event(event(EV_KEY, KEY_SPACE, 0));
  close_writer();
  sw.poll(4 * kRetryNs + 1);
  close(holder);
  EXPECT_FALSE(sw.connected());
  EXPECT_EQ(sw.counters().presses, 1u) << "the reopened device was not read";
  EXPECT_EQ(sw.reopenings(), 2u);
  EXPECT_NE(sw.summary().find("; 2 reopenings"), std::string::npos) << sw.summary();
}

TEST(EvdevSwitch, ARegularFileStartsReleasedAndEndsReleased) {
  // No EVIOCGKEY on a regular file: released, and its end is the end of the device.
  const std::string path =
      std::filesystem::temp_directory_path() / ("teleop_deadman_file_" + std::to_string(getpid()));
  {
    const input_event press = event(EV_KEY, KEY_SPACE, 1);
    FILE* f = std::fopen(path.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fwrite(&press, sizeof press, 1, f);
    std::fclose(f);
  }
  EvdevSwitch sw(Spec{path, KEY_SPACE, "KEY_SPACE"}, kRetryNs);
  sw.poll(0);
  EXPECT_FALSE(sw.connected());
  EXPECT_FALSE(sw.held());
  EXPECT_FALSE(sw.take());
  EXPECT_EQ(sw.counters().presses, 1u) << "the file was not read";
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace teleop::deadman
