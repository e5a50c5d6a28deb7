#include "teleop/config/yaml.hpp"

#include <yaml-cpp/eventhandler.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "teleop/core/error.hpp"
#include "teleop/core/file.hpp"

namespace teleop::config {
namespace {

/// Sees the parser's events (no tree is built) and throws at the first thing a plain file
/// does not hold.
class PlainYamlCheck : public YAML::EventHandler {
 public:
  explicit PlainYamlCheck(const std::string& file) : file_(file) {}

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1) refuse(mark, "a second YAML document ('---'): one is expected");
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    node(mark, anchor);
    entry(mark, nullptr);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t /*anchor*/) override {
    refuse(mark,
           "a YAML alias (*name): anchors and aliases are not accepted, write the "
           "values out");
  }
  void OnScalar(const YAML::Mark& mark, const std::string& /*tag*/, YAML::anchor_t anchor,
                const std::string& value) override {
    node(mark, anchor);
    entry(mark, &value);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string& /*tag*/, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value /*style*/) override {
    open(mark, anchor);
    entry(mark, nullptr);
    frames_.push_back({false, true, {}});
  }
  void OnSequenceEnd() override {
    --depth_;
    frames_.pop_back();
  }
  void OnMapStart(const YAML::Mark& mark, const std::string& /*tag*/, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value /*style*/) override {
    open(mark, anchor);
    entry(mark, nullptr);
    frames_.push_back({true, true, {}});
  }
  void OnMapEnd() override {
    --depth_;
    frames_.pop_back();
  }
  void OnAnchor(const YAML::Mark& mark, const std::string& name) override {
    refuse(mark, "a YAML anchor (&" + name +
                     "): anchors and aliases are not accepted, write "
                     "the values out");
  }

 private:
  [[noreturn]] void refuse(const YAML::Mark& mark, const std::string& what) const {
    throw PlainYamlError(file_, static_cast<std::size_t>(mark.line + 1), what);
  }
  void node(const YAML::Mark& mark, YAML::anchor_t anchor) const {
    // OnAnchor names it first where the parser reports one; this catches any other.
    if (anchor != YAML::NullAnchor) refuse(mark, "a YAML anchor: anchors are not accepted");
  }
  void open(const YAML::Mark& mark, YAML::anchor_t anchor) {
    node(mark, anchor);
    if (++depth_ > kMaxYamlDepth) {
      refuse(mark,
             "lists and mappings nested deeper than " + std::to_string(kMaxYamlDepth) + " levels");
    }
  }

  /// A node inside the innermost mapping is its next key or that key's value, in turn; a key
  /// seen before in the same mapping is refused (yaml-cpp would keep the first in silence).
  void entry(const YAML::Mark& mark, const std::string* scalar) {
    if (frames_.empty() || !frames_.back().map) return;
    Frame& f = frames_.back();
    const bool is_key = f.expect_key;
    f.expect_key = !f.expect_key;
    if (!is_key || scalar == nullptr) return;
    const auto [at, fresh] = f.keys.emplace(*scalar, mark.line + 1);
    if (!fresh) {
      refuse(mark, "the key '" + *scalar + "' a second time in one mapping (first on line " +
                       std::to_string(at->second) + "): each key once");
    }
  }

  struct Frame {
    bool map = false;
    bool expect_key = true;
    std::map<std::string, int> keys;  // key -> its line
  };
  const std::string& file_;
  int documents_ = 0;
  int depth_ = 0;
  std::vector<Frame> frames_;
};

}  // namespace

YAML::Node parse_plain_yaml(const std::string& text, const std::string& file) {
  {
    std::istringstream in(text);
    YAML::Parser parser(in);
    PlainYamlCheck check(file);
    while (parser.HandleNextDocument(check)) {
    }
  }
  return YAML::Load(text);
}

std::string read_yaml_text(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw ConfigError(path, std::filesystem::exists(path, ec)
                                ? "cannot open the file: not a file"
                                : "cannot open the file (" + open_failure(path) + ")");
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxYamlBytes) {
    throw ConfigError(path, "the file is " + std::to_string(size) + " bytes, more than the " +
                                std::to_string(kMaxYamlBytes) +
                                " a YAML file of this project may be");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path, "cannot open the file (" + open_failure(path) + ")");
  // Read at most one byte more than the bound: the file may grow after the size check.
  std::string text(kMaxYamlBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw ConfigError(path, "cannot read the file");
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxYamlBytes) {
    throw ConfigError(path, "the file is more than the " + std::to_string(kMaxYamlBytes) +
                                " bytes a YAML file of this project may be");
  }
  return text;
}

}  // namespace teleop::config
