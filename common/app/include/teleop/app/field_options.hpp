#pragma once
// The command-line options of a config table (teleop/config/field_table.hpp): every field the
// table gives an option() becomes that option, with the field's unit, range, default and doc
// as its help, and the field's own check on its value. After the parse, apply() sets the given
// ones over what the --config file (or the defaults) held. The same table makes
// --print-config: the file of every key with its default, unit, range and meaning, which is
// what the shipped reference file in config/components/ holds.
//
//   Settings defaults;
//   app::FieldOptions<Settings> options(cli, settings_table(), defaults, "teleop-waypoints");
//   ... app::run(cli, ..., [&] {
//     Settings s = load_settings(common.config);  // settings_table().read(node, s)
//     options.apply(s);                           // the command line wins
//
// A tool that shares a field with another shares its table (its entry and range), so the same
// option never has two ranges. The table must outlive the parse (a function's static, as the
// tables are).

#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "teleop/config/field_table.hpp"
#include "teleop/core/error.hpp"

namespace teleop::app {

template <typename S>
class FieldOptions {
 public:
  /// Adds the table's options to `cli` (defaults shown from `defaults`), and --print-config,
  /// whose text starts with `header` (comment lines naming the tool and its file).
  FieldOptions(CLI::App& cli, const config::FieldTable<S>& table, const S& defaults,
               const std::string& header)
      : given_(std::make_shared<std::vector<Given>>()) {
    for (const auto& f : table.fields()) {
      if (f.option.empty()) continue;
      auto given = given_;
      const std::string help = f.doc + " (" + (f.unit.empty() ? "" : f.unit + "; ") +
                               f.expected + "; default " + f.show(defaults) + "; config key " +
                               f.key + ")";
      const auto* field = &f;
      cli.add_option_function<std::string>(
             f.option,
             [given, field](const std::string& text) { given->push_back({field, text}); }, help)
          ->type_name(f.type)
          ->check(CLI::Validator(
              [field, defaults](std::string& text) {
                S scratch = defaults;
                const std::string expected = field->assign(text, scratch);
                return expected.empty() ? std::string()
                                        : "got '" + text + "', expected " + expected;
              },
              ""));
    }
    const std::string text = header + table.reference(defaults);
    cli.add_flag_callback(
        "--print-config",
        [text] {
          std::cout << text;
          throw CLI::Success();
        },
        "print a --config file of every key with its default, unit, range and meaning, then exit");
  }

  /// Sets the fields the command line gave over `values`.
  /// @throws ConfigError("command line", option, value, expected) for a value its check
  /// refused (the parse refuses it first).
  void apply(S& values) const {
    for (const Given& g : *given_) {
      const std::string expected = g.field->assign(g.text, values);
      if (!expected.empty()) throw ConfigError("command line", g.field->option, g.text, expected);
    }
  }

 private:
  struct Given {
    const typename config::FieldTable<S>::Field* field;
    std::string text;
  };
  std::shared_ptr<std::vector<Given>> given_;
};

}  // namespace teleop::app
