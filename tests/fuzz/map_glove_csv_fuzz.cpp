// Fuzzes teleop-map's glove CSV input end to end: the plain CSV (stamp_ns,v0,...,v21) and a
// recorded session's glove.csv, through the same run_mapping() the executable runs, into its
// output CSV. components/map/main.cpp is compiled into this target as it is (its main()
// renamed), so what is fuzzed is the executable's own code, not a copy.
//
// The first input byte picks the mapping (joint, fuzzy, hybrid) and whether the output stage
// blends and rate-limits (stamps then enter the arithmetic); the rest is the input file.
//
// Invariants: only teleop::Error leaves run_mapping (a malformed line names the file and the
// line); a refused input leaves no output file behind; an accepted one has a header and one
// row per sample, 26 fields each, every joint inside its joint range.

#include "fuzz_support.hpp"

#define main teleop_map_main
#include "../../components/map/main.cpp"
#undef main

namespace {

std::vector<std::string> fields_of(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(line.substr(start, comma - start));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const std::filesystem::path in_path = teleop::fuzz::scratch_dir() / "glove.csv";
  static const std::filesystem::path out_path = teleop::fuzz::scratch_dir() / "commands.csv";
  teleop::fuzz::write_file(in_path, teleop::fuzz::text_of(data + 1, size - 1));
  std::filesystem::remove(out_path);

  teleop::config::MappingConfig config;
  const char* kind = data[0] % 3 == 0 ? "joint" : data[0] % 3 == 1 ? "fuzzy" : "hybrid";
  if (data[0] & 0x80) {
    config.hybrid.blend_s = 0.2;
    config.hybrid.max_joint_speed_rad_s = 3.0;
    config.hybrid.mode = teleop::mapping::SwitchMode::kLatched;
  }
  teleop::map::Counts counts;
  try {
    teleop::pipeline::HandPipeline hand(kind, config, "");
    counts = teleop::map::run_mapping(hand, in_path.string(), out_path.string());
  } catch (const teleop::InputError& e) {
    FUZZ_CHECK(e.file() == in_path.string());
    FUZZ_CHECK(e.line() >= 1);
    FUZZ_CHECK(!std::filesystem::exists(out_path));
    FUZZ_CHECK(!std::filesystem::exists(out_path.string() + ".tmp"));
    return 0;
  } catch (const teleop::Error& e) {
    FUZZ_CHECK(std::string(e.what()).find(in_path.string()) != std::string::npos);
    FUZZ_CHECK(!std::filesystem::exists(out_path));
    return 0;
  } catch (const std::exception& e) {
    teleop::fuzz::unexpected(e, "non-teleop exception");
  }

  std::ifstream out(out_path);
  std::string line;
  FUZZ_CHECK(std::getline(out, line));
  FUZZ_CHECK(fields_of(line).size() == 26);
  std::size_t rows = 0;
  const auto& ranges = config.joint_space.joint_ranges;
  while (std::getline(out, line)) {
    ++rows;
    const auto f = fields_of(line);
    FUZZ_CHECK(f.size() == 26);
    FUZZ_CHECK(f[1] == "joint" || f[1] == "pose");
    for (std::size_t j = 0; j < teleop::mapping::kSahJointCount; ++j) {
      double q = 0;
      FUZZ_CHECK(teleop::csv::parse_field(f[13 + j], q));
      FUZZ_CHECK(q >= ranges[j].min && q <= ranges[j].max);
    }
  }
  FUZZ_CHECK(rows == counts.samples);
  return 0;
}
