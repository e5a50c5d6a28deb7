// FieldOptions: the command-line options of a config table take the table's ranges and checks,
// set only what was given over what the file held, and --print-config prints the file.

#include "teleop/app/field_options.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "teleop/config/config_node.hpp"

namespace teleop::app {
namespace {

struct Example {
  double rate_hz = 50.0;
  int retries = 3;
  std::string mode = "auto";
  bool torque_off = true;
  double no_option = 1.0;
};

const config::FieldTable<Example>& table() {
  static const config::FieldTable<Example> t =
      config::FieldTable<Example>()
          .number("rate_hz", &Example::rate_hz, "Hz", {20, 200}, "commands a second")
          .option("--rate")
          .integer("retries", &Example::retries, "", 0, 10, "tries before a fault")
          .option("--retries")
          .text("mode", &Example::mode, "how it starts", {"auto", "manual"})
          .option("--mode")
          .flag("torque_off", &Example::torque_off, "torque off at the end")
          .option("--torque-off")
          .number("no_option", &Example::no_option, "", {0, 2}, "a file-only key");
  return t;
}

/// Parses `args` over a file's values; "" on success, else the parse's error.
std::string parse(std::vector<std::string> args, Example& values) {
  CLI::App cli("t");
  const FieldOptions<Example> options(cli, table(), Example{}, "# header\n");
  args.insert(args.begin(), "t");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  try {
    cli.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  options.apply(values);
  return "";
}

TEST(FieldOptions, GivenOptionsOverrideTheFilesValuesAndTheOthersKeepThem) {
  Example values;
  config::ConfigNode node = config::ConfigNode::parse("rate_hz: 100\nretries: 5\n", "f.yaml");
  table().read(node, values);
  ASSERT_EQ(parse({"--rate", "150", "--mode", "manual", "--torque-off", "false"}, values), "");
  EXPECT_DOUBLE_EQ(values.rate_hz, 150.0);
  EXPECT_EQ(values.retries, 5);  // from the file: not given
  EXPECT_EQ(values.mode, "manual");
  EXPECT_FALSE(values.torque_off);
  EXPECT_DOUBLE_EQ(values.no_option, 1.0);
}

TEST(FieldOptions, AValueOutsideTheTablesRangeIsRefusedNamingTheOptionAndTheRange) {
  Example values;
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--rate", "5"}, {"--rate", "nan"}, {"--rate", "1e999"},
        {"--rate", "100x"}, {"--retries", "2.5"}, {"--retries", "11"}, {"--mode", "fast"},
        {"--torque-off", "yes"}}) {
    const std::string e = parse(args, values);
    EXPECT_NE(e.find(args[0]), std::string::npos) << args[1] << ": " << e;
    EXPECT_NE(e.find("got '" + args[1] + "'"), std::string::npos) << e;
  }
  EXPECT_NE(parse({"--rate", "5"}, values).find("a number in [20, 200]"), std::string::npos);
  EXPECT_NE(parse({"--mode", "fast"}, values).find("one of auto|manual"), std::string::npos);
  EXPECT_DOUBLE_EQ(values.rate_hz, 50.0);  // nothing applied
}

TEST(FieldOptions, OnlyTheFieldsWithAnOptionAreOnTheCommandLine) {
  Example values;
  EXPECT_NE(parse({"--no-option", "1"}, values), "");
  CLI::App cli("t");
  const FieldOptions<Example> options(cli, table(), Example{}, "");
  const std::string help = cli.help();
  EXPECT_NE(help.find("--rate"), std::string::npos);
  EXPECT_NE(help.find("default 50; config key rate_hz"), std::string::npos) << help;
  EXPECT_NE(help.find("--print-config"), std::string::npos);
}

TEST(FieldOptions, PrintConfigPrintsTheHeaderAndEveryKeyThenEndsTheParse) {
  CLI::App cli("t");
  const FieldOptions<Example> options(cli, table(), Example{}, "# header\n");
  std::string arg0 = "t", arg1 = "--print-config";
  char* argv[] = {arg0.data(), arg1.data()};
  testing::internal::CaptureStdout();
  EXPECT_THROW(cli.parse(2, argv), CLI::Success);
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_EQ(out, "# header\n" + table().reference(Example{}));
  EXPECT_NE(out.find("no_option: 1"), std::string::npos) << out;
}

}  // namespace
}  // namespace teleop::app
