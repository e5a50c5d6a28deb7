// Fuzzes the wrist replay CSV parser (teleop::synthetic::parse_wrist_csv, what
// teleop-tracker --replay FILE reads).
//
// Invariants: only teleop::Error leaves the parser, naming the file and a line; an accepted
// file has at least one sample, replay offsets that start at 0, never go back and never
// jump by more than kMaxGapNs, finite positions and unit quaternions.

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
    samples = teleop::synthetic::parse_wrist_csv(in, "wrist.csv").samples;
  } catch (const teleop::Error& e) {
    FUZZ_CHECK(std::string(e.what()).rfind("wrist.csv:", 0) == 0);
    return 0;
  } catch (const std::exception& e) {
    teleop::fuzz::unexpected(e, "non-teleop exception");
  }
  FUZZ_CHECK(!samples.empty());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto& s = samples[i];
    if (i == 0) FUZZ_CHECK(s.offset_ns == 0);
    if (i > 0) {
      FUZZ_CHECK(s.offset_ns >= samples[i - 1].offset_ns);
      FUZZ_CHECK(s.offset_ns - samples[i - 1].offset_ns <= teleop::synthetic::kMaxGapNs);
    }
    FUZZ_CHECK(s.position.allFinite());
    FUZZ_CHECK(s.orientation.coeffs().allFinite());
    FUZZ_CHECK(std::abs(s.orientation.norm() - 1.0) < 1e-12);
  }
  return 0;
}
