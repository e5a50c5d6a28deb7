// Fuzzes the model file readers (teleop::learning ModelReader, SvmModel::read, Mlp::read,
// read_linear) through the two model kinds the mappings load (gesture: SVM + regressions,
// direct: MLPs), and the SVM and MLP records alone under the kinds "svm" and "mlp".
//
// Every input is read twice: as it is (the envelope: magic, version, kind, hash), and with its
// closing hash line recomputed, so that the fuzzer reaches the records behind the hash.
//
// Invariants: only ModelError leaves a reader, naming the file; an accepted model written out
// again reads back to the same text; an SVM classifies a finite sample into one of its labels;
// the gesture and direct mappings built from an accepted model either refuse a sample of
// finite glove angles or give a gesture in 1..3 and progress and motor commands in [0, 1]
// (never NaN).

#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_support.hpp"
#include "teleop/gesture/direct.hpp"
#include "teleop/gesture/gesture.hpp"
#include "teleop/learning/mlp.hpp"
#include "teleop/learning/model_file.hpp"
#include "teleop/learning/svm.hpp"

namespace {

namespace tl = teleop::learning;
namespace tg = teleop::gesture;
constexpr const char* kFile = "fuzz.model";

std::string with_hash(std::string_view text) {
  std::string body(text);
  if (!body.empty() && body.back() == '\n') body.pop_back();
  const std::size_t nl = body.rfind('\n');
  const std::string_view last =
      nl == std::string::npos ? std::string_view(body) : std::string_view(body).substr(nl + 1);
  if (last.rfind("end fnv1a64 ", 0) == 0) body.resize(nl == std::string::npos ? 0 : nl);
  body.push_back('\n');
  char hash[40];
  std::snprintf(hash, sizeof hash, "end fnv1a64 %016llx\n",
                static_cast<unsigned long long>(tl::fnv1a64(body)));
  return body + hash;
}

/// Finite glove angles from the input's bytes (rad, within +-pi), for the predictions.
std::vector<double> angles_from(std::string_view text, std::size_t n) {
  std::vector<double> a(n, 0.0);
  for (std::size_t i = 0; i < n && i < text.size(); ++i) {
    a[i] = (static_cast<unsigned char>(text[text.size() - 1 - i]) - 128.0) / 128.0 * M_PI;
  }
  return a;
}

template <typename F>
void expect_model_errors_only(F&& read) {
  try {
    read();
  } catch (const tl::ModelError& e) {
    FUZZ_CHECK(std::string(e.what()).rfind(std::string(kFile) + ": ", 0) == 0);
  } catch (const std::exception& e) {
    teleop::fuzz::unexpected(e, "non-ModelError exception");
  }
}

void check_learned(const tg::LearnedResult& r, bool gesture) {
  if (gesture) {
    FUZZ_CHECK(r.gesture >= 1 && r.gesture <= 3);
    FUZZ_CHECK(r.progress >= 0.0 && r.progress <= 1.0);
  }
  for (const double m : r.motors) FUZZ_CHECK(m >= 0.0 && m <= 1.0);
}

void read_all(const std::string& text, std::string_view bytes) {
  expect_model_errors_only([&] {
    tg::GestureModel m = tg::parse_gesture_model(text, kFile);
    const std::string written = tg::gesture_model_text(m);
    FUZZ_CHECK(tg::gesture_model_text(tg::parse_gesture_model(written, kFile)) == written);
    const auto x = angles_from(bytes, tg::kGloveAngles);
    const int label = m.classifier.predict(x);
    FUZZ_CHECK(label >= 1 && label <= 3);
    const tg::GestureMapping mapping(std::move(m), tg::default_adapt_waypoints());
    for (const auto& in : {x, std::vector<double>(tg::kGloveAngles, 0.0),
                           std::vector<double>(tg::kGloveAngles, 1e6)}) {
      // nullopt (refused) is allowed for any model; what is returned must be in range.
      if (const auto r = mapping.map(in)) check_learned(*r, true);
    }
  });
  expect_model_errors_only([&] {
    tg::DirectModel m = tg::parse_direct_model(text, kFile);
    const std::string written = tg::direct_model_text(m);
    FUZZ_CHECK(tg::direct_model_text(tg::parse_direct_model(written, kFile)) == written);
    const std::vector<tg::FingerGroup> groups = m.groups;
    const tg::DirectMapping mapping(std::move(m), groups, kFile);
    const auto x = angles_from(bytes, tg::kGloveAngles);
    for (const auto& in : {x, std::vector<double>(tg::kGloveAngles, 0.0),
                           std::vector<double>(tg::kGloveAngles, 1e6)}) {
      if (const auto r = mapping.map(in)) check_learned(*r, false);
    }
  });
  expect_model_errors_only([&] {
    tl::ModelReader r(text, "svm", kFile);
    const tl::SvmModel m = tl::SvmModel::read(r);
    r.finish();
    tl::ModelWriter w("svm");
    m.write(w);
    const std::string written = w.finish();
    tl::ModelReader r2(written, "svm", kFile);
    const tl::SvmModel m2 = tl::SvmModel::read(r2);
    tl::ModelWriter w2("svm");
    m2.write(w2);
    FUZZ_CHECK(w2.finish() == written);
    const auto x = angles_from(bytes, m.features());
    const int label = m.predict(x);
    bool known = false;
    for (const int l : m.labels()) known = known || l == label;
    FUZZ_CHECK(known);
  });
  expect_model_errors_only([&] {
    tl::ModelReader r(text, "mlp", kFile);
    const tl::Mlp m = tl::Mlp::read(r);
    r.finish();
    tl::ModelWriter w("mlp");
    m.write(w);
    const std::string written = w.finish();
    tl::ModelReader r2(written, "mlp", kFile);
    tl::ModelWriter w2("mlp");
    tl::Mlp::read(r2).write(w2);
    FUZZ_CHECK(w2.finish() == written);
    std::vector<double> out(m.outputs());
    m.predict(angles_from(bytes, m.inputs()), out);
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes = teleop::fuzz::text_of(data, size);
  read_all(std::string(bytes), bytes);
  read_all(with_hash(bytes), bytes);
  return 0;
}
