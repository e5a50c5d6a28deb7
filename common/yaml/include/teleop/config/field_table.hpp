#pragma once
// One table per configuration struct: each field is listed once, with its key, member, unit,
// range, default and doc, and everything about that field comes from the table: the YAML
// loader (ConfigNode::get with the range as its check), the command-line option that overrides
// it (option(); teleop/app/field_options.hpp adds them to a command line), the reference text
// of the config files and docs (reference()), and the checks' wording. Adding a field is one
// line.
//
//   const FieldTable<DynamixelConfig>& table() {
//     static const FieldTable<DynamixelConfig> t = FieldTable<DynamixelConfig>()
//         .number("baud", &DynamixelConfig::baud, "bit/s", {9600, 4.5e6}, "the bus's baud rate")
//         .text("device", &DynamixelConfig::device, "the serial port").option("--device");
//     return t;
//   }
//   table().read(node, cfg);   // every key the table names; unknown keys: node.finish()
//
// Lists, nested sections and cross-field rules stay in the loader that uses the table: the
// table holds the scalar fields, which are most of them.

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "teleop/config/config_node.hpp"
#include "teleop/core/format.hpp"

namespace teleop::config {

/// An inclusive range of a number field.
struct NumberRange {
  double lo = 0.0;
  double hi = 0.0;
};

template <typename S>
class FieldTable {
 public:
  struct Field {
    std::string key;
    std::string unit;  // "ms", "rad/s", "bit/s"; empty for a name or a flag
    std::string doc;
    /// "a number in [1, 1000]", "one of auto|manual", "true or false", "a non-empty text"
    std::string expected;
    std::function<void(ConfigNode&, S&)> read;
    std::function<std::string(const S&)> show;  // the field's value as YAML text
    /// Sets the field from a text (a command line's value): "" when done, else `expected`.
    std::function<std::string(const std::string&, S&)> assign;
    std::string option;  // the command-line option that overrides it ("--rate"); "" for none
    std::string type;    // the value's kind on a command line: FLOAT, INT, TEXT or BOOLEAN
  };

  /// A double in [range.lo, range.hi].
  FieldTable& number(std::string key, double S::*member, std::string unit, NumberRange range,
                     std::string doc) {
    const std::string expected =
        "a number in [" + format_double(range.lo) + ", " + format_double(range.hi) + "]";
    Field f{std::move(key), std::move(unit), std::move(doc), expected, {}, {}, {}, {}, {}};
    f.type = "FLOAT";
    const std::string k = f.key;
    f.read = [k, member, range](ConfigNode& node, S& out) {
      node.get<double>(k, out.*member, in_range(range.lo, range.hi));
    };
    f.show = [member](const S& s) { return format_double(s.*member); };
    f.assign = [member, range, expected](const std::string& text, S& out) {
      const auto v = parse_number(text);
      if (!v || !(*v >= range.lo && *v <= range.hi)) return expected;
      out.*member = *v;
      return std::string();
    };
    fields_.push_back(std::move(f));
    return *this;
  }

  /// An integer in [lo, hi].
  FieldTable& integer(std::string key, int S::*member, std::string unit, int lo, int hi,
                      std::string doc) {
    const std::string expected =
        "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    Field f{std::move(key), std::move(unit), std::move(doc), expected, {}, {}, {}, {}, {}};
    f.type = "INT";
    const std::string k = f.key;
    f.read = [k, member, lo, hi](ConfigNode& node, S& out) {
      node.get<int>(k, out.*member, int_in_range(lo, hi));
    };
    f.show = [member](const S& s) { return std::to_string(s.*member); };
    f.assign = [member, lo, hi, expected](const std::string& text, S& out) {
      const auto v = parse_number(text);
      if (!v || std::floor(*v) != *v || *v < lo || *v > hi) return expected;
      out.*member = static_cast<int>(*v);
      return std::string();
    };
    fields_.push_back(std::move(f));
    return *this;
  }

  /// A text: one of `choices`, or any non-empty text when there are none.
  FieldTable& text(std::string key, std::string S::*member, std::string doc,
                   std::vector<std::string> choices = {}) {
    std::string expected = "a non-empty text";
    if (!choices.empty()) {
      expected = "one of ";
      for (std::size_t i = 0; i < choices.size(); ++i) expected += (i ? "|" : "") + choices[i];
    }
    Field f{std::move(key), "", std::move(doc), expected, {}, {}, {}, {}, {}};
    f.type = "TEXT";
    const std::string k = f.key;
    f.read = [k, member, choices](ConfigNode& node, S& out) {
      Check<std::string> check = choices.empty() ? Check<std::string>([](const std::string& v) {
        return v.empty() ? std::string("a non-empty text") : std::string();
      })
                                                 : one_of(choices);
      node.get<std::string>(k, out.*member, check);
    };
    f.show = [member](const S& s) { return s.*member; };
    f.assign = [member, choices, expected](const std::string& text, S& out) {
      bool ok = !text.empty();
      if (!choices.empty()) {
        ok = false;
        for (const std::string& c : choices) ok = ok || c == text;
      }
      if (!ok) return expected;
      out.*member = text;
      return std::string();
    };
    fields_.push_back(std::move(f));
    return *this;
  }

  /// true or false.
  FieldTable& flag(std::string key, bool S::*member, std::string doc) {
    Field f{std::move(key), "", std::move(doc), "true or false", {}, {}, {}, {}, {}};
    f.type = "BOOLEAN";
    const std::string k = f.key;
    f.read = [k, member](ConfigNode& node, S& out) { node.get<bool>(k, out.*member); };
    f.show = [member](const S& s) { return std::string(s.*member ? "true" : "false"); };
    f.assign = [member](const std::string& text, S& out) {
      if (text != "true" && text != "false") return std::string("true or false");
      out.*member = text == "true";
      return std::string();
    };
    fields_.push_back(std::move(f));
    return *this;
  }

  /// Names the command-line option that overrides the field added last ("--rate"): the
  /// option takes the field's range, unit and doc (teleop/app/field_options.hpp).
  FieldTable& option(std::string flag) {
    if (!fields_.empty()) fields_.back().option = std::move(flag);
    return *this;
  }

  /// Reads every field the table names that `node` has (the others keep their values).
  /// @throws ConfigError naming file, key, value and the field's range.
  void read(ConfigNode& node, S& out) const {
    for (const Field& f : fields_) f.read(node, out);
  }

  /// The reference lines of a config file: "key: VALUE  # unit; expected: doc", one a field,
  /// with `values`' values (the defaults, for the shipped files).
  std::string reference(const S& values, const std::string& indent = "") const {
    std::string out;
    for (const Field& f : fields_) {
      out += indent + f.key + ": " + f.show(values) + "  # ";
      if (!f.unit.empty()) out += f.unit + "; ";
      out += f.expected + ": " + f.doc + "\n";
    }
    return out;
  }

  const std::vector<Field>& fields() const { return fields_; }
  /// The field of that key, or nullptr.
  const Field* find(const std::string& key) const {
    for (const Field& f : fields_) {
      if (f.key == key) return &f;
    }
    return nullptr;
  }

 private:
  /// A whole text read as a finite number; nothing for "", "1x", "nan", "inf", "1e999".
  static std::optional<double> parse_number(const std::string& text) {
    if (text.empty()) return std::nullopt;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(text.c_str(), &end);
    if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) {
      return std::nullopt;
    }
    return v;
  }

  std::vector<Field> fields_;
};

}  // namespace teleop::config
