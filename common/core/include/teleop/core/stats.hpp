#pragma once
// Summary statistics of a series of durations or values (latency, errors).

#include <cstddef>
#include <vector>

namespace teleop {

/// Collects values and reports percentiles. Not thread-safe.
class Series {
 public:
  void add(double value) { values_.push_back(value); }
  std::size_t count() const { return values_.size(); }
  bool empty() const { return values_.empty(); }
  /// Percentile q in [0, 100] by nearest rank on the sorted values; 0 when empty.
  double percentile(double q) const;
  double mean() const;
  double max() const;
  double min() const;

 private:
  mutable std::vector<double> values_;
  void sort() const;
};

}  // namespace teleop
