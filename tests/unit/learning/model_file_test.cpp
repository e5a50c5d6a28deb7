// Model files: a truncated, corrupted or mismatched file is refused with a message naming the
// file and the problem, never a crash.

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "teleop/gesture/direct.hpp"
#include "teleop/gesture/gesture.hpp"
#include "teleop/learning/model_file.hpp"

namespace teleop::learning {
namespace {

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ModelError& e) {
    return e.what();
  }
  return "(no ModelError)";
}

std::string small_model() {
  ModelWriter w("test");
  const long long dims[] = {2, 3};
  w.record("dims", dims);
  const double v[] = {0.1, -2.5e-300, 3.0};
  w.record("values", v);
  return w.finish();
}

void read_small(const std::string& text) {
  ModelReader r(text, "test", "small.model");
  (void)r.integers("dims", 2);
  (void)r.numbers("values", 3);
  r.finish();
}

TEST(ModelFile, ReadsWhatItWrote) {
  const std::string text = small_model();
  ModelReader r(text, "test", "small.model");
  EXPECT_EQ(r.integers("dims", 2), (std::vector<long long>{2, 3}));
  EXPECT_EQ(r.numbers("values", 3), (std::vector<double>{0.1, -2.5e-300, 3.0}));
  r.finish();
}

TEST(ModelFile, RefusesEveryTruncation) {
  const std::string text = small_model();
  for (std::size_t n = 0; n < text.size(); ++n) {
    EXPECT_THROW(read_small(text.substr(0, n)), ModelError) << "cut at " << n;
  }
  EXPECT_NE(message_of([&] { read_small(text.substr(0, text.size() - 20)); }).find("truncated"),
            std::string::npos);
}

TEST(ModelFile, RefusesEveryCorruptedByte) {
  const std::string text = small_model();
  for (std::size_t i = 0; i < text.size(); ++i) {
    std::string bad = text;
    bad[i] = static_cast<char>(bad[i] ^ 0x04);
    EXPECT_THROW(read_small(bad), ModelError) << "byte " << i;
  }
  std::string bad = text;
  bad[text.find("0.1")] = '9';
  EXPECT_EQ(message_of([&] { read_small(bad); }).rfind("small.model: corrupt", 0), 0u);
}

TEST(ModelFile, NamesAWrongKindVersionOrRecord) {
  EXPECT_NE(message_of([&] {
              ModelReader r(small_model(), "gesture", "f");
            }).find("holds a 'test' model, expected a 'gesture' model"),
            std::string::npos);
  EXPECT_NE(
      message_of([&] { ModelReader r("hello\n", "test", "f"); }).find("not a teleop model file"),
      std::string::npos);
  // A well-hashed file of another version.
  std::string body = "teleop-model 2 test\n";
  const std::string v2 = body + "end fnv1a64 " + [&] {
    char b[17];
    std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(fnv1a64(body)));
    return std::string(b);
  }() + "\n";
  EXPECT_NE(message_of([&] { ModelReader r(v2, "test", "f"); }).find("format version 2"),
            std::string::npos);
  ModelReader r(small_model(), "test", "f");
  EXPECT_NE(message_of([&] {
              (void)r.integers("values", 2);
            }).find("expected the record 'values', got 'dims'"),
            std::string::npos);
}

TEST(ModelFile, RefusesAMissingFile) {
  EXPECT_NE(message_of([] { (void)read_model_text("/nonexistent/x.model"); }).find("cannot open"),
            std::string::npos);
}

TEST(ModelFile, RefusesAFolderAFifoAndAnOversizedFile) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("teleop-model-file-test-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  // A FIFO would block a plain read forever (no writer): refused before it is opened.
  const std::string fifo = (dir / "model.fifo").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(message_of([&] { (void)read_model_text(fifo); }),
            fifo + ": cannot open the model file: not a regular file");
  EXPECT_EQ(message_of([&] { (void)read_model_text(dir.string()); }),
            dir.string() + ": cannot open the model file: not a regular file");
  const std::string big = (dir / "big.model").string();
  {
    std::ofstream out(big, std::ios::binary);
    out.seekp(static_cast<std::streamoff>(kMaxModelBytes));  // a sparse file one byte too long
    out.put('\n');
  }
  EXPECT_EQ(message_of([&] { (void)read_model_text(big); }),
            big + ": the file is larger than the " + std::to_string(kMaxModelBytes) +
                " bytes a model file may be");
  std::filesystem::remove_all(dir);
}

/// The file text with one record changed and the hash made right again: a valid file that
/// does not fit.
std::string rehash(std::string text, const std::string& from, const std::string& to) {
  const std::size_t end = text.rfind("end fnv1a64 ");
  std::string body = text.substr(0, end);
  body.replace(body.find(from), from.size(), to);
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(fnv1a64(body)));
  return body + "end fnv1a64 " + b + "\n";
}

TEST(ModelFile, ShippedGestureModelLoadsAndRefusesMismatchedDimensions) {
  const std::string path = std::string(TELEOP_SOURCE_DIR) + "/config/models/gesture_manus.model";
  const std::string text = read_model_text(path);
  EXPECT_NO_THROW((void)gesture::parse_gesture_model(text, path));
  // 19 features: every later record then has the wrong count.
  EXPECT_THROW(
      (void)gesture::parse_gesture_model(rehash(text, "svm_dims 20 ", "svm_dims 19 "), "g"),
      ModelError);
  const std::string labels = message_of([&] {
    (void)gesture::parse_gesture_model(rehash(text, "svm_labels 1 2 3", "svm_labels 1 2 4"), "g");
  });
  EXPECT_NE(labels.find("labels must be the gesture ids"), std::string::npos) << labels;
  EXPECT_NE(message_of([&] {
              (void)gesture::parse_direct_model(text, "g");
            }).find("holds a 'gesture' model"),
            std::string::npos);
}

TEST(ModelFile, DirectModelForOtherFingerGroupsIsRefused) {
  const std::string path = std::string(TELEOP_SOURCE_DIR) + "/config/models/direct_manus.model";
  gesture::DirectModel model = gesture::load_direct_model(path);
  auto groups = gesture::default_finger_groups();
  EXPECT_NO_THROW(gesture::DirectMapping(model, groups, path));
  std::swap(groups[1].inputs[0], groups[1].inputs[1]);
  const std::string why = message_of([&] { gesture::DirectMapping(model, groups, path); });
  EXPECT_NE(
      why.find("finger group 1 is index [5, 6, 7] -> [3, 4], the config says index [6, 5, 7]"),
      std::string::npos)
      << why;
}

}  // namespace
}  // namespace teleop::learning
