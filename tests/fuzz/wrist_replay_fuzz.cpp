// Fuzzes the wrist replay CSV parser (teleop::synthetic::parse_wrist_csv, what
// teleop-tracker --replay FILE reads).
//
// Invariants: only teleop::Error leaves the parser, naming the file and a line; an accepted
// file has at least one sample, stamps strictly increasing, finite positions and unit
// quaternions.

#include <cmath>
#include <sstream>
#include <string>

#include "fuzz_support.hpp"
#include "teleop/core/error.hpp"
#include "teleop/synthetic/wrist_replay.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in{std::string(teleop::fuzz::text_of(data, size))};
  std::vector<teleop::synthetic::ReplaySample> samples;
  try {
    samples = teleop::synthetic::parse_wrist_csv(in, "wrist.csv");
  } catch (const teleop::Error& e) {
    FUZZ_CHECK(std::string(e.what()).rfind("wrist.csv:", 0) == 0);
    return 0;
  } catch (const std::exception& e) {
    teleop::fuzz::unexpected(e, "non-teleop exception");
  }
  FUZZ_CHECK(!samples.empty());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto& s = samples[i];
    if (i > 0) FUZZ_CHECK(s.stamp_ns > samples[i - 1].stamp_ns);
    FUZZ_CHECK(s.position.allFinite());
    FUZZ_CHECK(s.orientation.coeffs().allFinite());
    FUZZ_CHECK(std::abs(s.orientation.norm() - 1.0) < 1e-12);
  }
  return 0;
}
