#include "teleop/core/stats.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace teleop {

void Series::sort() const {
  // add() may have appended since the last sort; sorting an almost sorted vector is cheap.
  std::sort(values_.begin(), values_.end());
}

double Series::percentile(double q) const {
  if (values_.empty()) return 0.0;
  sort();
  const double clamped = std::clamp(q, 0.0, 100.0);
  const auto rank = static_cast<std::size_t>(
      std::ceil(clamped / 100.0 * static_cast<double>(values_.size())));
  return values_[rank == 0 ? 0 : rank - 1];
}

double Series::mean() const {
  if (values_.empty()) return 0.0;
  return std::accumulate(values_.begin(), values_.end(), 0.0) /
         static_cast<double>(values_.size());
}

double Series::max() const {
  return values_.empty() ? 0.0 : *std::max_element(values_.begin(), values_.end());
}

double Series::min() const {
  return values_.empty() ? 0.0 : *std::min_element(values_.begin(), values_.end());
}

}  // namespace teleop
