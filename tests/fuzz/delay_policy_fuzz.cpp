// Fuzzes the reader-path delay properties (teleop::dds::parse_delay_policy), as a QoS profile's
// <propertiesPolicy> hands them over, and the schedule built from an accepted policy.
//
// Input: one property a line, "name=value" (a line without '=' is a name with an empty
// value); after a line "%%", the stamps of samples to admit, 12 bytes each: source and
// reception time, each 4 bytes of seconds since the epoch (31 bits, as Fast DDS's Time_t
// holds them) and 2 bytes of fraction.
//
// Invariants: only ConfigError leaves the parser, naming the profile; an accepted policy has a
// delay in [0, 600 s], a jitter in [0, 60 s], a drop ratio in [0, 1]; a schedule releases
// every admitted sample no earlier than its reference time + delay, never before the sample
// ahead of it, and no later than reference + delay + jitter unless held back by that order;
// drops are counted; a drop ratio of 0 drops nothing, of 1 everything.

#include <fastdds/rtps/attributes/PropertyPolicy.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>

#include "fuzz_support.hpp"
#include "teleop/core/error.hpp"
#include "teleop/dds/delay.hpp"

namespace {
constexpr const char* kWhere = "fuzz.xml: profile teleop/hand/command";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto parts = teleop::fuzz::split_parts(teleop::fuzz::text_of(data, size), "%%");
  eprosima::fastrtps::rtps::PropertyPolicy properties;
  std::string_view props = parts[0];
  std::size_t start = 0;
  while (start < props.size()) {
    const std::size_t nl = props.find('\n', start);
    const std::size_t end = nl == std::string_view::npos ? props.size() : nl;
    const std::string_view line = props.substr(start, end - start);
    const std::size_t eq = line.find('=');
    properties.properties().emplace_back(
        std::string(line.substr(0, eq)),
        eq == std::string_view::npos ? std::string() : std::string(line.substr(eq + 1)));
    start = end + 1;
  }

  teleop::dds::DelayPolicy p;
  try {
    p = teleop::dds::parse_delay_policy(properties, kWhere);
  } catch (const teleop::ConfigError& e) {
    FUZZ_CHECK(e.file() == kWhere);
    return 0;
  } catch (const std::exception& e) {
    teleop::fuzz::unexpected(e, "non-ConfigError exception");
  }
  FUZZ_CHECK(p.delay_ns >= 0 && p.delay_ns <= 600'000'000'000'000);
  FUZZ_CHECK(p.jitter_ns >= 0 && p.jitter_ns <= 60'000'000'000'000);
  FUZZ_CHECK(p.drop_ratio >= 0.0 && p.drop_ratio <= 1.0);
  FUZZ_CHECK(p.active() == (p.delay_ns > 0 || p.jitter_ns > 0 || p.drop_ratio > 0.0));
  FUZZ_CHECK(!p.describe().empty());

  if (parts.size() < 2) return 0;
  teleop::dds::DelaySchedule schedule(p);
  const std::string_view stamps = parts[1];
  std::int64_t last_due = std::numeric_limits<std::int64_t>::min();
  std::uint64_t admitted = 0, dropped = 0;
  for (std::size_t at = 0; at + 12 <= stamps.size(); at += 12) {
    // Stamps as Fast DDS gives them: Time_t, non-negative int32 seconds and a fraction.
    std::uint32_t source_s = 0, reception_s = 0;
    std::uint16_t source_frac = 0, reception_frac = 0;
    std::memcpy(&source_s, stamps.data() + at, 4);
    std::memcpy(&source_frac, stamps.data() + at + 4, 2);
    std::memcpy(&reception_s, stamps.data() + at + 6, 4);
    std::memcpy(&reception_frac, stamps.data() + at + 10, 2);
    source_s &= 0x7FFF'FFFF;
    reception_s &= 0x7FFF'FFFF;
    const std::int64_t source_ns = source_s * 1'000'000'000LL + source_frac * 15'259LL;
    const std::int64_t reception_ns = reception_s * 1'000'000'000LL + reception_frac * 15'259LL;
    ++admitted;
    const auto due = schedule.admit(source_ns, reception_ns);
    if (!due) {
      ++dropped;
      FUZZ_CHECK(p.drop_ratio > 0.0);
      continue;
    }
    FUZZ_CHECK(p.drop_ratio < 1.0);
    const std::int64_t reference =
        p.reference == teleop::dds::DelayPolicy::Reference::kSource ? source_ns : reception_ns;
    FUZZ_CHECK(*due >= reference + p.delay_ns);
    FUZZ_CHECK(*due >= last_due);
    FUZZ_CHECK(*due == last_due || *due <= reference + p.delay_ns + p.jitter_ns);
    last_due = *due;
  }
  FUZZ_CHECK(schedule.dropped() == dropped && dropped <= admitted);
  return 0;
}
