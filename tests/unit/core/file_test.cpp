// write_file_atomic: the whole file or the old one, and no temporary file left behind.

#include "teleop/core/file.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "teleop/core/error.hpp"

namespace teleop {
namespace {

namespace fs = std::filesystem;

class WriteFileAtomic : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) /
           ("teleop_file_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  static std::string read(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  /// The message of the teleop::Error `action` throws, or a note that it threw none.
  template <typename F>
  static std::string error_of(F action) {
    try {
      action();
    } catch (const Error& e) {
      return e.what();
    }
    return "(no teleop::Error thrown)";
  }

  fs::path dir_;
};

TEST_F(WriteFileAtomic, WritesTheContentsAndLeavesNoTemporaryFile) {
  const std::string p = path("out.csv");
  const std::string text = std::string("a,b\n1,2\n") + std::string(100000, 'x') + '\0' + "end";
  write_file_atomic(p, text);
  EXPECT_EQ(read(p), text);
  EXPECT_FALSE(fs::exists(p + ".tmp"));
}

TEST_F(WriteFileAtomic, ReplacesAnExistingFileWhole) {
  const std::string p = path("model");
  write_file_atomic(p, "old contents, longer than the new ones\n");
  write_file_atomic(p, "new\n");
  EXPECT_EQ(read(p), "new\n");
  write_file_atomic(p, "");
  EXPECT_EQ(read(p), "");
  EXPECT_EQ(fs::file_size(p), 0u);
}

TEST_F(WriteFileAtomic, NamesThePathWhenTheFolderDoesNotExist) {
  const std::string p = path("no-such-folder/out.yaml");
  const std::string what = error_of([&] { write_file_atomic(p, "x"); });
  EXPECT_NE(what.find(p), std::string::npos) << what;
  EXPECT_NE(what.find("No such file or directory"), std::string::npos) << what;
  EXPECT_FALSE(fs::exists(p + ".tmp"));
}

TEST_F(WriteFileAtomic, LeavesNoTemporaryFileWhenTheRenameFails) {
  // A folder in the way: the temporary file is written, the rename over a non-empty folder
  // fails (EISDIR / ENOTEMPTY).
  const std::string p = path("taken");
  fs::create_directories(p + "/inside");
  const std::string what = error_of([&] { write_file_atomic(p, "x"); });
  EXPECT_NE(what.find(p + ": cannot write the file: rename"), std::string::npos) << what;
  EXPECT_FALSE(fs::exists(p + ".tmp"));
  EXPECT_TRUE(fs::is_directory(p + "/inside"));
}

TEST_F(WriteFileAtomic, KeepsTheOldFileAndLeavesNoTemporaryFileWhenAWriteFails) {
  // The file-size limit makes write() fail half-way with EFBIG (SIGXFSZ ignored), as a full
  // disk would; this works as root, which permissions would not stop.
  const std::string p = path("calibration.yaml");
  write_file_atomic(p, "old\n");
  rlimit before{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &before), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = before;
  small.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  const std::string what = error_of([&] { write_file_atomic(p, std::string(100000, 'y')); });
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &before), 0);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_NE(what.find(p + ": cannot write the file: write to " + p + ".tmp"), std::string::npos)
      << what;
  EXPECT_EQ(read(p), "old\n");
  EXPECT_FALSE(fs::exists(p + ".tmp"));
}

TEST_F(WriteFileAtomic, ReplaceFileAtomicPutsAFinishedFileIntoPlace) {
  const std::string p = path("plot.png");
  { std::ofstream(p + ".tmp") << "png bytes"; }
  replace_file_atomic(p + ".tmp", p);
  EXPECT_EQ(read(p), "png bytes");
  EXPECT_FALSE(fs::exists(p + ".tmp"));
  const std::string what = error_of([&] { replace_file_atomic(p + ".tmp", p); });
  EXPECT_NE(what.find(p + ": cannot write the file: open of " + p + ".tmp"), std::string::npos)
      << what;
  EXPECT_EQ(read(p), "png bytes");
}

}  // namespace
}  // namespace teleop
