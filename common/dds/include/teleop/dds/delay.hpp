#pragma once
// Delay and fault injection in the reader path, set by QoS profile properties
// (docs/interfaces.md, docs/qos.md):
//
//   <data_reader profile_name="teleop/hand/command">
//     <propertiesPolicy><properties>
//       <property><name>teleop.delay.ms</name><value>1000</value></property>
//     </properties></propertiesPolicy>
//   </data_reader>
//
// | property                  | meaning                                                 | default |
// | teleop.delay.ms           | release each sample at its reference time + delay       | 0       |
// | teleop.delay.jitter_ms    | plus a uniform random extra delay in [0, jitter]        | 0       |
// | teleop.delay.drop_ratio   | drop this fraction of samples                           | 0       |
// | teleop.delay.reference    | source: the writer's source timestamp (clocks in sync); | source  |
// |                           | reception: the time the sample reached this host        |         |
// | teleop.delay.seed         | seed of the jitter and drop draws                       | 1       |
//
// Samples leave in the order they arrived: a sample is never released before the one ahead
// of it, so with jitter the effective delay of a sample is at least the one before it.

#include <cstdint>
#include <optional>
#include <random>
#include <string>

#include <fastdds/rtps/attributes/PropertyPolicy.h>

namespace teleop::dds {

struct DelayPolicy {
  std::int64_t delay_ns = 0;
  std::int64_t jitter_ns = 0;
  double drop_ratio = 0.0;
  enum class Reference { kSource, kReception } reference = Reference::kSource;
  std::uint64_t seed = 1;

  bool active() const { return delay_ns > 0 || jitter_ns > 0 || drop_ratio > 0.0; }
  std::string describe() const;
};

/// Reads the teleop.delay.* properties. @throws ConfigError naming `where` (the QoS file and
/// profile), the property, the value and the expectation. Unknown teleop.* names are refused.
DelayPolicy parse_delay_policy(const eprosima::fastrtps::rtps::PropertyPolicy& properties,
                               const std::string& where);

/// When each admitted sample is due, as a pure function of its stamps. Not thread-safe.
class DelaySchedule {
 public:
  explicit DelaySchedule(const DelayPolicy& policy);
  /// The CLOCK_REALTIME time (ns) at which the sample is due, or nullopt if it is dropped.
  [[nodiscard]] std::optional<std::int64_t> admit(std::int64_t source_ns, std::int64_t reception_ns);
  std::uint64_t dropped() const { return dropped_; }

 private:
  DelayPolicy policy_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  std::int64_t last_due_ns_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace teleop::dds
