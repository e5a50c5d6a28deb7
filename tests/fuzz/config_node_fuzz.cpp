// Fuzzes teleop::config::ConfigNode on arbitrary YAML text: parse(), then every kind of read
// (get of each type, lists, arrays, rows, children, finish) on every key the text holds.
//
// Invariants: the only exception that leaves a ConfigNode is teleop::ConfigError, and its
// message names the file; a value get() accepted reads back the same from a re-parse of the
// emitted YAML.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "teleop/config/config_node.hpp"

namespace {

using teleop::config::ConfigNode;
constexpr const char* kFile = "fuzz.yaml";

template <typename F>
void expect_config_error_only(F&& read) {
  try {
    read();
  } catch (const teleop::ConfigError& e) {
    FUZZ_CHECK(e.file() == kFile);
    FUZZ_CHECK(std::string(e.what()).find(kFile) != std::string::npos);
  } catch (const std::exception& e) {
    teleop::fuzz::unexpected(e, "non-ConfigError exception");
  }
}

/// Every read a loader makes, on every key of `node`, then its children, `depth` levels down.
void read_everything(ConfigNode node, const YAML::Node& raw, int depth) {
  if (!raw.IsMap()) return;
  for (const auto& entry : raw) {
    const std::string key = entry.first.Scalar();
    expect_config_error_only([&] {
      double d = 0;
      node.get<double>(key, d, teleop::config::in_range(-1e6, 1e6));
      FUZZ_CHECK(d >= -1e6 && d <= 1e6);
    });
    expect_config_error_only([&] {
      int i = 0;
      node.get<int>(key, i, teleop::config::int_in_range(0, 100));
      FUZZ_CHECK(i >= 0 && i <= 100);
    });
    expect_config_error_only([&] {
      bool b = false;
      node.get<bool>(key, b);
    });
    expect_config_error_only([&] {
      std::string s;
      node.get<std::string>(key, s, teleop::config::one_of({"a", "b"}));
      FUZZ_CHECK(s.empty() || s == "a" || s == "b");
    });
    expect_config_error_only([&] {
      std::vector<double> v;
      node.get_list<double>(key, v, std::nullopt, teleop::config::positive());
      for (double x : v) FUZZ_CHECK(x > 0.0);
    });
    expect_config_error_only([&] {
      std::array<int, 3> a{};
      node.get_array<int, 3>(key, a);
    });
    expect_config_error_only([&] {
      std::vector<std::vector<double>> rows;
      node.get_rows<double>(key, rows, 2, 2);
      FUZZ_CHECK(rows.empty() || (rows.size() == 2 && rows[0].size() == 2 && rows[1].size() == 2));
    });
    if (depth > 0) {
      expect_config_error_only([&] { read_everything(node.child(key), entry.second, depth - 1); });
    }
  }
  expect_config_error_only([&] { node.finish(); });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(teleop::fuzz::text_of(data, size));
  std::optional<ConfigNode> root;
  try {
    root.emplace(ConfigNode::parse(text, kFile));
  } catch (const teleop::ConfigError& e) {
    FUZZ_CHECK(e.file() == kFile);
    return 0;
  } catch (const std::exception& e) {
    teleop::fuzz::unexpected(e, "non-ConfigError exception from parse()");
  }
  const YAML::Node raw = YAML::Load(text);  // parse() accepted it, so this cannot throw
  read_everything(*root, raw, 3);

  // An accepted text emitted and parsed again holds the same scalars.
  YAML::Emitter out;
  out << raw;
  if (!out.good()) return 0;
  std::optional<ConfigNode> again;
  try {
    again.emplace(ConfigNode::parse(out.c_str(), kFile));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "emitted:\n%s\n", out.c_str());
    teleop::fuzz::unexpected(e, "refusal of the re-emitted accepted YAML");
  }
  for (const auto& entry : raw) {
    if (!entry.second.IsScalar()) continue;
    // yaml-cpp's emitter rewrites invalid UTF-8 and control bytes (not ours): printable ASCII
    // keys and scalars only.
    const auto printable = [](const std::string& text) {
      return std::none_of(text.begin(), text.end(), [](char ch) { return ch < 0x20 || ch > 0x7e; });
    };
    const std::string& scalar = entry.second.Scalar();
    const std::string key = entry.first.Scalar();
    if (!printable(scalar) || !printable(key)) continue;
    std::string a = "unset", b = "unset";
    root->get<std::string>(key, a);
    again->get<std::string>(key, b);
    FUZZ_CHECK(a == b);
  }
  return 0;
}
