// ConfigNode: typed reads from YAML, checks, unknown-key rejection and the exact error texts
// ("FILE: KEY: got VALUE, expected EXPECTED").

#include "teleop/config/config_node.hpp"

#include <gtest/gtest.h>

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "teleop/core/error.hpp"
#include "temp_dir.hpp"

namespace teleop::config {
namespace {

/// The message of the ConfigError `action` throws, or a note that it threw none.
std::string error_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no ConfigError thrown)";
}

ConfigNode parse(const std::string& text) { return ConfigNode::parse(text, "f.yaml"); }

// --- Reading ----------------------------------------------------------------------------------

TEST(ConfigNode, ReadsEverySupportedType) {
  ConfigNode root = parse("rate: 2.5\ncount: -3\nenabled: true\nname: udp\n");
  double rate = 0;
  int count = 0;
  bool enabled = false;
  std::string name;
  root.get("rate", rate);
  root.get("count", count);
  root.get("enabled", enabled);
  root.get("name", name);
  EXPECT_EQ(rate, 2.5);
  EXPECT_EQ(count, -3);
  EXPECT_TRUE(enabled);
  EXPECT_EQ(name, "udp");
  EXPECT_NO_THROW(root.finish());
}

TEST(ConfigNode, LeavesTheDefaultWhenAKeyIsAbsent) {
  ConfigNode root = parse("other: 1\n");
  double rate = 7.0;
  root.get("rate", rate, positive());
  EXPECT_EQ(rate, 7.0);
  EXPECT_FALSE(root.has("rate"));
  EXPECT_TRUE(root.has("other"));
}

TEST(ConfigNode, TreatsAnEmptyFileAsAllDefaults) {
  ConfigNode root = parse("");
  int n = 4;
  root.get("n", n);
  EXPECT_EQ(n, 4);
  EXPECT_NO_THROW(root.finish());
}

TEST(ConfigNode, ReadsAListOfAnyLengthWhenNoLengthIsRequired) {
  ConfigNode root = parse("values: [1, 2.5, -3]\n");
  std::vector<double> values;
  root.get_list<double>("values", values, std::nullopt);
  EXPECT_EQ(values, (std::vector<double>{1.0, 2.5, -3.0}));
}

TEST(ConfigNode, ReadsAFixedSizeArray) {
  ConfigNode root = parse("origin: [0.5, 0, 0.4]\n");
  std::array<double, 3> origin{};
  root.get_array<double, 3>("origin", origin);
  EXPECT_EQ(origin, (std::array<double, 3>{0.5, 0.0, 0.4}));
}

TEST(ConfigNode, NamesNestedKeysWithTheirFullPath) {
  ConfigNode root = parse("glove:\n  synthetic:\n    seed: x\n");
  ConfigNode synthetic = root.child("glove").child("synthetic");
  EXPECT_EQ(synthetic.path_of("seed"), "glove.synthetic.seed");
  int seed = 0;
  EXPECT_EQ(error_of([&] { synthetic.get("seed", seed); }),
            "f.yaml: glove.synthetic.seed: got 'x', expected an integer");
}

TEST(ConfigNode, GivesAnEmptyChildForAnAbsentSection) {
  ConfigNode root = parse("a: 1\n");
  int a = 0;
  root.get("a", a);
  ConfigNode section = root.child("missing");
  double v = 3.0;
  section.get("v", v);
  EXPECT_EQ(v, 3.0);
  EXPECT_NO_THROW(section.finish());
  EXPECT_NO_THROW(root.finish());
}

// --- Unknown keys -----------------------------------------------------------------------------

TEST(ConfigNode, RejectsAnUnknownKeyWithTheExactMessage) {
  ConfigNode root = parse("rate_hz: 5\nrat_hz: 3\n");
  double rate = 0;
  root.get("rate_hz", rate);
  EXPECT_EQ(error_of([&] { root.finish(); }),
            "f.yaml: rat_hz: got an unknown key, expected one of the documented keys");
}

TEST(ConfigNode, RejectsAnUnknownKeyInASectionWithItsPath) {
  ConfigNode root = parse("synthetic:\n  seed: 1\n  seeed: 2\n");
  ConfigNode synthetic = root.child("synthetic");
  int seed = 0;
  synthetic.get("seed", seed);
  EXPECT_NO_THROW(root.finish());
  EXPECT_EQ(error_of([&] { synthetic.finish(); }),
            "f.yaml: synthetic.seeed: got an unknown key, expected one of the documented keys");
}

TEST(ConfigNode, RejectsAnUnknownSection) {
  ConfigNode root = parse("rate_hz: 5\nextra:\n  a: 1\n");
  double rate = 0;
  root.get("rate_hz", rate);
  EXPECT_EQ(error_of([&] { root.finish(); }),
            "f.yaml: extra: got an unknown key, expected one of the documented keys");
}

TEST(ConfigNode, ReportsTheUnknownKeysFileAndKeyFields) {
  ConfigNode root = parse("bogus: 1\n");
  try {
    root.finish();
    FAIL() << "finish() accepted an unknown key";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "f.yaml");
    EXPECT_EQ(e.key(), "bogus");
  }
}

TEST(ConfigNode, RejectsADuplicatedKey) {
  // YAML requires unique keys; yaml-cpp keeps both entries and get() would read the first.
  const std::string message = error_of([] {
    ConfigNode root = parse("rate_hz: 100\nrate_hz: 5\n");
    double rate = 0;
    root.get("rate_hz", rate);
    root.finish();
  });
  EXPECT_TRUE(message.rfind("f.yaml: ", 0) == 0 && message.find("rate_hz") != std::string::npos)
      << message;
}

TEST(ConfigNode, RejectsANonScalarKeyWithAConfigError) {
  EXPECT_EQ(error_of([] { parse("? [a, b]\n: 1\n"); }),
            "f.yaml: (top level): got a key that is a list (line 1), expected plain keys");
}

TEST(ConfigNode, RejectsAKeyWithAControlByteOrOver128BytesWithoutEchoingIt) {
  EXPECT_EQ(error_of([] { parse("rate_hz: 1\nsec\x18tion:\n  a\xc3\xa9: 2\n"); }),
            "f.yaml: (top level): got a key with a control or non-ASCII byte (line 2), expected "
            "keys of at most 128 printable ASCII characters");
  EXPECT_EQ(error_of([] { parse("s:\n  a\xc3\xa9: 2\n"); }),
            "f.yaml: s: got a key with a control or non-ASCII byte (line 2), expected "
            "keys of at most 128 printable ASCII characters");
  EXPECT_EQ(error_of([] { parse(std::string(129, 'k') + ": 1\n"); }),
            "f.yaml: (top level): got a key of 129 bytes (line 1), expected "
            "keys of at most 128 printable ASCII characters");
  (void)parse(std::string(128, 'k') + ": 1\n");  // the longest key taken
}

// --- Wrong types --------------------------------------------------------------------------------

TEST(ConfigNode, RejectsTextWhereANumberIsExpected) {
  ConfigNode root = parse("rate_hz: fast\n");
  double rate = 100.0;
  EXPECT_EQ(error_of([&] { root.get("rate_hz", rate); }),
            "f.yaml: rate_hz: got 'fast', expected a finite number");
  EXPECT_EQ(rate, 100.0);
}

TEST(ConfigNode, RejectsANonFiniteNumber) {
  ConfigNode root = parse("rate_hz: .nan\nscale: .inf\n");
  double v = 0;
  EXPECT_EQ(error_of([&] { root.get("rate_hz", v); }),
            "f.yaml: rate_hz: got '.nan', expected a finite number");
  EXPECT_EQ(error_of([&] { root.get("scale", v); }),
            "f.yaml: scale: got '.inf', expected a finite number");
}

TEST(ConfigNode, RejectsAnEmptyValueWhereANumberIsExpected) {
  ConfigNode root = parse("rate_hz:\n");
  double rate = 0;
  EXPECT_EQ(error_of([&] { root.get("rate_hz", rate); }),
            "f.yaml: rate_hz: got nothing, expected a finite number");
}

TEST(ConfigNode, RejectsAFractionWhereAnIntegerIsExpected) {
  ConfigNode root = parse("seed: 1.5\n");
  int seed = 0;
  EXPECT_EQ(error_of([&] { root.get("seed", seed); }),
            "f.yaml: seed: got '1.5', expected an integer");
}

TEST(ConfigNode, RejectsAnIntegerBeyondInt) {
  ConfigNode root = parse("seed: 3000000000\n");
  int seed = 0;
  EXPECT_EQ(error_of([&] { root.get("seed", seed); }),
            "f.yaml: seed: got '3000000000', expected an integer");
}

TEST(ConfigNode, RejectsANonBooleanWhereABooleanIsExpected) {
  ConfigNode root = parse("enabled: maybe\n");
  bool enabled = false;
  EXPECT_EQ(error_of([&] { root.get("enabled", enabled); }),
            "f.yaml: enabled: got 'maybe', expected true or false");
}

TEST(ConfigNode, RejectsAListWhereAStringIsExpected) {
  ConfigNode root = parse("name: [a, b]\n");
  std::string name;
  EXPECT_EQ(error_of([&] { root.get("name", name); }),
            "f.yaml: name: got a list, expected a string");
}

TEST(ConfigNode, RejectsAScalarWhereASectionIsExpected) {
  ConfigNode root = parse("wrist: 3\n");
  EXPECT_EQ(error_of([&] { (void)root.child("wrist"); }),
            "f.yaml: wrist: got '3', expected a mapping of keys");
}

TEST(ConfigNode, RejectsATopLevelThatIsNotAMapping) {
  EXPECT_EQ(error_of([] { (void)parse("- 1\n- 2\n"); }),
            "f.yaml: (top level): got a list, expected a mapping of keys");
}

// --- Checks -------------------------------------------------------------------------------------

TEST(ConfigNode, RejectsAValueThatFailsItsRangeCheck) {
  ConfigNode root = parse("rate_hz: 0.5\n");
  double rate = 100.0;
  EXPECT_EQ(error_of([&] { root.get("rate_hz", rate, in_range(1.0, 5000.0)); }),
            "f.yaml: rate_hz: got '0.5', expected a number in [1, 5000]");
  EXPECT_EQ(rate, 100.0);  // a rejected value is not stored
}

TEST(ConfigNode, AcceptsTheBoundsOfARange) {
  ConfigNode root = parse("lo: 1\nhi: 5000\n");
  double lo = 0;
  double hi = 0;
  root.get("lo", lo, in_range(1.0, 5000.0));
  root.get("hi", hi, in_range(1.0, 5000.0));
  EXPECT_EQ(lo, 1.0);
  EXPECT_EQ(hi, 5000.0);
}

TEST(ConfigNode, StatesWhatEachCheckExpects) {
  ConfigNode root = parse("a: 0\nb: -1\nc: 70000\nd: can0\n");
  double v = 0;
  int i = 0;
  std::string s;
  EXPECT_EQ(error_of([&] { root.get("a", v, positive()); }),
            "f.yaml: a: got '0', expected a number > 0");
  EXPECT_EQ(error_of([&] { root.get("b", v, non_negative()); }),
            "f.yaml: b: got '-1', expected a number >= 0");
  EXPECT_EQ(error_of([&] { root.get("c", i, int_in_range(0, 65534)); }),
            "f.yaml: c: got '70000', expected an integer in [0, 65534]");
  EXPECT_EQ(error_of([&] { root.get<std::string>("d", s, one_of({"udp", "socketcan"})); }),
            "f.yaml: d: got 'can0', expected one of udp|socketcan");
}

// --- Lists --------------------------------------------------------------------------------------

TEST(ConfigNode, RejectsAListOfTheWrongLength) {
  ConfigNode root = parse("weights: [1, 2, 3]\n");
  std::vector<double> weights;
  EXPECT_EQ(error_of([&] { root.get_list<double>("weights", weights, 2); }),
            "f.yaml: weights: got a list of 3, expected a list of 2 elements");
}

TEST(ConfigNode, RejectsAnArrayOfTheWrongLength) {
  ConfigNode root = parse("origin: [1, 2]\n");
  std::array<double, 3> origin{};
  EXPECT_EQ(error_of([&] { root.get_array<double, 3>("origin", origin); }),
            "f.yaml: origin: got a list of 2, expected a list of 3 elements");
}

TEST(ConfigNode, RejectsAScalarWhereAListIsExpected) {
  ConfigNode root = parse("weights: 5\n");
  std::vector<double> weights;
  EXPECT_EQ(error_of([&] { root.get_list<double>("weights", weights, std::nullopt); }),
            "f.yaml: weights: got '5', expected a list");
}

TEST(ConfigNode, NamesTheElementThatHasTheWrongType) {
  ConfigNode root = parse("weights: [1, 2, x]\n");
  std::vector<double> weights;
  EXPECT_EQ(error_of([&] { root.get_list<double>("weights", weights, 3); }),
            "f.yaml: weights[2]: got 'x', expected a finite number");
}

TEST(ConfigNode, NamesTheElementThatFailsItsCheck) {
  ConfigNode root = parse("weights: [1, -2, 3]\n");
  std::vector<double> weights{9.0};
  EXPECT_EQ(error_of([&] { root.get_list<double>("weights", weights, 3, non_negative()); }),
            "f.yaml: weights[1]: got '-2', expected a number >= 0");
  EXPECT_EQ(weights, std::vector<double>{9.0});
}

// --- Files --------------------------------------------------------------------------------------

using ConfigNodeFile = teleop::test::TempDirTest;

TEST_F(ConfigNodeFile, LoadsAFileAndNamesItInErrors) {
  const std::string path = write_file("glove.yaml", "rate_hz: 0\n");
  ConfigNode root = ConfigNode::load_file(path);
  EXPECT_EQ(root.file(), path);
  double rate = 0;
  EXPECT_EQ(error_of([&] { root.get("rate_hz", rate, positive()); }),
            path + ": rate_hz: got '0', expected a number > 0");
}

TEST_F(ConfigNodeFile, SaysWhyAFileCannotBeOpened) {
  const std::string loop = (dir_ / "loop.yaml").string();
  std::filesystem::create_symlink(loop, loop);
  EXPECT_EQ(error_of([&] { (void)ConfigNode::load_file(loop); }),
            loop + ": cannot open the file (Too many levels of symbolic links)");
  const std::string dangling = (dir_ / "dangling.yaml").string();
  std::filesystem::create_symlink((dir_ / "gone.yaml").string(), dangling);
  EXPECT_EQ(error_of([&] { (void)ConfigNode::load_file(dangling); }),
            dangling + ": cannot open the file (No such file or directory)");
}

TEST_F(ConfigNodeFile, RejectsAMissingFile) {
  const std::string path = (dir_ / "absent.yaml").string();
  EXPECT_EQ(error_of([&] { (void)ConfigNode::load_file(path); }),
            path + ": cannot open the file (No such file or directory)");
  try {
    (void)ConfigNode::load_file(path);
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.key(), "");
  }
}

TEST_F(ConfigNodeFile, RejectsBrokenYamlNamingTheLine) {
  const std::string path = write_file("broken.yaml", "a: 1\nb: [1, 2\nc: 3\n");
  const std::string message = error_of([&] { (void)ConfigNode::load_file(path); });
  EXPECT_EQ(message.rfind(path + ": line 3: invalid YAML: ", 0), 0u) << message;
}

TEST_F(ConfigNodeFile, RejectsBadIndentationNamingTheLine) {
  const std::string path = write_file("indent.yaml", "a: 1\nb: 2\n  c: 3\n");
  const std::string message = error_of([&] { (void)ConfigNode::load_file(path); });
  EXPECT_EQ(message.rfind(path + ": line 3: invalid YAML: ", 0), 0u) << message;
}

TEST_F(ConfigNodeFile, RejectsADirectoryGivenAsTheFile) {
  // A directory opens as a stream but cannot be read; it must not load as an empty file.
  const std::string message = error_of([&] { (void)ConfigNode::load_file(dir_.string()); });
  EXPECT_EQ(message.rfind(dir_.string() + ": ", 0), 0u) << message;
}

}  // namespace
}  // namespace teleop::config
