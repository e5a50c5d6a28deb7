// app::refuse_non_finite: every floating-point option refuses NaN and the infinities, naming
// the option, the value and the range the option accepts.

#include "teleop/app/app.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

namespace teleop::app {
namespace {

struct Options {
  double rate = 100.0;
  double duration = 0.0;
  double speed_factor = 1.0;
  std::optional<double> speed;
  double plain = 0.0;
  int count = 1;
  std::vector<double> gains;
};

/// Parses `args` with a command line like the executables'; "" when accepted, else the
/// CLI11 error text.
std::string parse(const std::vector<std::string>& args, Options& o) {
  CLI::App cli{"test"};
  cli.add_option("--rate", o.rate, "Hz")->check(CLI::Range(1.0, 5000.0));
  cli.add_option("--duration", o.duration, "s")->check(CLI::NonNegativeNumber);
  cli.add_option("--factor", o.speed_factor, "x")->check(CLI::PositiveNumber);
  cli.add_option("--speed", o.speed, "x")->check(CLI::Range(0.01, 100.0));
  cli.add_option("--plain", o.plain, "no check of its own");
  cli.add_option("--count", o.count, "n")->check(CLI::Range(1, 10));
  cli.add_option("--gains", o.gains, "list");
  refuse_non_finite(cli);
  std::vector<std::string> argv{"test"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> pointers;
  for (auto& a : argv) pointers.push_back(a.data());
  try {
    cli.parse(static_cast<int>(pointers.size()), pointers.data());
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return "";
}

TEST(RefuseNonFinite, RefusesNanNamingTheOptionTheValueAndTheRange) {
  Options o;
  EXPECT_EQ(parse({"--rate", "nan"}, o), "--rate: got nan, expected a finite number in [1 - 5000]");
  EXPECT_EQ(parse({"--duration", "NaN"}, o), "--duration: got NaN, expected a finite number >= 0");
  EXPECT_EQ(parse({"--factor", "-nan"}, o), "--factor: got -nan, expected a finite number > 0");
  EXPECT_EQ(parse({"--speed", "nan"}, o),
            "--speed: got nan, expected a finite number in [0.01 - 100]");
  EXPECT_EQ(parse({"--plain", "nan"}, o), "--plain: got nan, expected a finite number");
  EXPECT_EQ(parse({"--gains", "1", "nan"}, o), "--gains: got nan, expected a finite number");
  EXPECT_EQ(o.rate, 100.0);
  EXPECT_FALSE(o.speed.has_value());
}

TEST(RefuseNonFinite, RefusesTheInfinitiesAndWhatReadsAsOne) {
  Options o;
  for (const char* v : {"inf", "-inf", "infinity", "INF", "1e999", "-1e400"}) {
    EXPECT_EQ(parse({"--duration", v}, o),
              std::string("--duration: got ") + v + ", expected a finite number >= 0");
    EXPECT_EQ(parse({"--plain", v}, o),
              std::string("--plain: got ") + v + ", expected a finite number");
  }
  EXPECT_EQ(o.duration, 0.0);
}

TEST(RefuseNonFinite, KeepsFiniteValuesAndTheOptionsOwnChecks) {
  Options o;
  EXPECT_EQ(parse({"--rate", "250.5", "--duration", "1e3", "--speed", "0.5", "--plain", "-1e300",
                   "--gains", "1", "2.5"},
                  o),
            "");
  EXPECT_EQ(o.rate, 250.5);
  EXPECT_EQ(o.duration, 1000.0);
  EXPECT_EQ(o.speed, 0.5);
  EXPECT_EQ(o.plain, -1e300);
  EXPECT_EQ(o.gains, (std::vector<double>{1.0, 2.5}));
  // Out of range and not a number: CLI11's own messages, as before.
  EXPECT_NE(parse({"--rate", "0.5"}, o).find("--rate"), std::string::npos);
  EXPECT_NE(parse({"--rate", "fast"}, o).find("fast"), std::string::npos);
  // Integer options are not floating-point ones: "nan" is simply not an integer.
  EXPECT_NE(parse({"--count", "nan"}, o), "");
}

}  // namespace
}  // namespace teleop::app
