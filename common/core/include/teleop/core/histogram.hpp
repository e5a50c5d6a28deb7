#pragma once
// A bounded summary of a long series of values (latencies, errors): a histogram of fixed,
// logarithmically spaced bins, so that hours at 1 kHz take the same memory as a second.
//
// Exact: the count, the minimum, the maximum, the mean (from a running sum) and the counts
// of values outside the resolved range. Approximate, with a stated bound: the percentiles.
//
// Bins. A value v with lowest <= |v| < highest falls into the bin [a, a * gamma) of |v| (one
// set of bins for each sign), a = lowest * gamma^i, gamma = (1 + e) / (1 - e) for the
// relative error e. A percentile is the nearest-rank value of the sorted series (rank
// ceil(q / 100 * count), as Series::percentile), reported as its bin's representative
// 2 a gamma / (1 + gamma), clamped to [min, max]. So:
//   - for |true value| in [lowest, highest): |reported - true| <= e * |true| (relative);
//   - for |true value| < lowest (the zero bin): reported 0 (clamped), |error| < lowest;
//   - for |true value| >= highest (the overflow bins): reported +-highest clamped to
//     [min, max], the value is only known to be beyond; overflow() counts them.
// Non-finite values are not added: rejected() counts them.
//
// Memory: 2 * ceil(ln(highest / lowest) / ln(gamma)) + 3 counters of 8 bytes, fixed at
// construction (the defaults: 1 us .. 1000 s in ms at 1 %: 2 * 1037 + 3 bins, about 17 KB).
// Not thread-safe.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace teleop {

class Histogram {
 public:
  struct Options {
    double lowest = 1e-3;          // smallest resolved magnitude, in the caller's unit (> 0)
    double highest = 1e6;          // largest resolved magnitude (> lowest)
    double relative_error = 0.01;  // e of the percentiles, in (0, 0.5]
  };

  /// What a report needs, in the unit of the values added.
  struct Summary {
    std::uint64_t count = 0;
    double min = 0, max = 0, mean = 0;  // exact; 0 when empty
    double p50 = 0, p90 = 0, p99 = 0, p999 = 0;
    std::uint64_t overflow = 0;  // |v| >= highest
    std::uint64_t rejected = 0;  // non-finite values, not counted
    double relative_error = 0;   // the bound of the percentiles (see the header)
    double lowest = 0;           // below this magnitude the error is absolute, < lowest
    /// One JSON object: {"count": .., "min": .., "max": .., "mean": .., "p50": .., "p90": ..,
    /// "p99": .., "p999": .., "overflow": .., "rejected": .., "relative_error": ..,
    /// "lowest": .., "estimate": "fixed-bin histogram"}; numbers as %.17g (format_double(v, 17)),
    /// a non-finite one (JSON has none) as 0.
    std::string to_json() const;
  };

  /// @throws ConfigError unless 0 < lowest < highest (finite) and 0 < relative_error <= 0.5.
  Histogram();
  explicit Histogram(const Options& options);

  void add(double value);
  /// Adds every value of `other`, which must have the same options. @throws ConfigError
  /// otherwise.
  void merge(const Histogram& other);
  /// Empties it (the bins stay allocated).
  void clear();

  std::uint64_t count() const { return count_; }
  bool empty() const { return count_ == 0; }
  /// Nearest-rank percentile q in [0, 100] (clamped), within the bound above; 0 when empty.
  double percentile(double q) const;
  double mean() const { return count_ == 0 ? 0.0 : sum_ / static_cast<double>(count_); }
  double min() const { return count_ == 0 ? 0.0 : min_; }
  double max() const { return count_ == 0 ? 0.0 : max_; }
  std::uint64_t overflow() const { return overflow_; }
  std::uint64_t rejected() const { return rejected_; }
  double relative_error() const { return options_.relative_error; }
  const Options& options() const { return options_; }
  Summary summary() const;
  /// The counts re-binned onto coarser bins for a plot: for ascending `edges` e_0 < .. < e_k,
  /// k + 2 counts: below e_0 (the zero and negative bins too), [e_0, e_1), .., [e_k-1, e_k),
  /// then e_k and beyond. Each fixed bin goes whole to the coarse bin holding its
  /// representative, so the counts add up to count() exactly and a value within
  /// relative_error of an edge may land beside it. Empty when `edges` is.
  std::vector<std::uint64_t> counts_in(const std::vector<double>& edges) const;
  /// The bytes this object holds, itself and its bins: the same after any number of add().
  std::size_t memory_bytes() const;

 private:
  std::size_t bin_of(double value) const;
  double representative(std::size_t bin) const;

  Options options_;
  double log_gamma_ = 0;
  std::size_t per_sign_ = 0;  // bins per sign inside [lowest, highest)
  // Layout: [0, per_sign) negative, magnitude descending from the overflow side:
  // bin 0 = v <= -highest, bins 1..per_sign = -[a_i * gamma, a_i) ... ; then the zero bin;
  // then the positive bins ascending, last = v >= highest. See bin_of().
  std::vector<std::uint64_t> bins_;
  std::uint64_t count_ = 0, overflow_ = 0, rejected_ = 0;
  double sum_ = 0, min_ = 0, max_ = 0;
};

/// "p50 X / p99 Y / max Z <unit> (n=N, fixed-bin histogram, percentiles within +-E %)".
std::string describe(const Histogram::Summary& s, const std::string& unit);

}  // namespace teleop
