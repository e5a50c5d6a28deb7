#include "teleop/core/histogram.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "teleop/core/error.hpp"
#include "teleop/core/format.hpp"

namespace teleop {

namespace {
/// A number of the JSON summary: %.17g, and a non-finite value (JSON has none) as 0.
std::string json_number(double v) { return format_double(std::isfinite(v) ? v : 0.0, 17); }
}  // namespace

Histogram::Histogram() : Histogram(Options{}) {}

Histogram::Histogram(const Options& options) : options_(options) {
  const auto& o = options_;
  if (!(std::isfinite(o.lowest) && o.lowest > 0)) {
    throw ConfigError("Histogram", "lowest", format_double(o.lowest), "a finite value > 0");
  }
  if (!(std::isfinite(o.highest) && o.highest > o.lowest)) {
    throw ConfigError("Histogram", "highest", format_double(o.highest),
                      "a finite value > lowest (" + format_double(o.lowest) + ")");
  }
  if (!(o.relative_error > 0 && o.relative_error <= 0.5)) {
    throw ConfigError("Histogram", "relative_error", format_double(o.relative_error),
                      "a value in (0, 0.5]");
  }
  log_gamma_ = std::log((1 + o.relative_error) / (1 - o.relative_error));
  per_sign_ = static_cast<std::size_t>(std::ceil(std::log(o.highest / o.lowest) / log_gamma_));
  per_sign_ = std::max<std::size_t>(per_sign_, 1);
  bins_.assign(2 * per_sign_ + 3, 0);
}

std::size_t Histogram::bin_of(double v) const {
  const double mag = std::abs(v);
  const std::size_t zero = per_sign_ + 1;
  if (mag < options_.lowest) return zero;
  if (mag >= options_.highest) return v < 0 ? 0 : 2 * per_sign_ + 2;
  auto m =
      static_cast<std::size_t>(std::clamp(std::floor(std::log(mag / options_.lowest) / log_gamma_),
                                          0.0, static_cast<double>(per_sign_ - 1)));
  // log() may round across a bin edge: settle on the bin whose [a, a * gamma) holds mag.
  while (m > 0 && mag < options_.lowest * std::exp(static_cast<double>(m) * log_gamma_)) --m;
  while (m + 1 < per_sign_ &&
         mag >= options_.lowest * std::exp(static_cast<double>(m + 1) * log_gamma_)) {
    ++m;
  }
  return v < 0 ? per_sign_ - m : zero + 1 + m;
}

double Histogram::representative(std::size_t bin) const {
  const std::size_t zero = per_sign_ + 1;
  if (bin == zero) return 0.0;
  if (bin == 0) return -options_.highest;
  if (bin == 2 * per_sign_ + 2) return options_.highest;
  const bool negative = bin < zero;
  const std::size_t m = negative ? per_sign_ - bin : bin - zero - 1;
  const double gamma = std::exp(log_gamma_);
  const double a = options_.lowest * std::exp(static_cast<double>(m) * log_gamma_);
  const double r = 2 * a * gamma / (1 + gamma);
  return negative ? -r : r;
}

void Histogram::add(double value) {
  if (!std::isfinite(value)) {
    ++rejected_;
    return;
  }
  if (count_ == 0) {
    min_ = max_ = value;
  } else {
    min_ = std::min(min_, value);
    max_ = std::max(max_, value);
  }
  ++count_;
  sum_ += value;
  if (std::abs(value) >= options_.highest) ++overflow_;
  ++bins_[bin_of(value)];
}

void Histogram::merge(const Histogram& other) {
  if (other.options_.lowest != options_.lowest || other.options_.highest != options_.highest ||
      other.options_.relative_error != options_.relative_error) {
    throw ConfigError("Histogram::merge", "options", "different bins",
                      "histograms with the same lowest, highest and relative_error");
  }
  rejected_ += other.rejected_;
  if (other.count_ == 0) return;
  if (count_ == 0) {
    min_ = other.min_;
    max_ = other.max_;
  } else {
    min_ = std::min(min_, other.min_);
    max_ = std::max(max_, other.max_);
  }
  count_ += other.count_;
  overflow_ += other.overflow_;
  sum_ += other.sum_;
  for (std::size_t i = 0; i < bins_.size(); ++i) bins_[i] += other.bins_[i];
}

void Histogram::clear() {
  std::fill(bins_.begin(), bins_.end(), 0);
  count_ = overflow_ = rejected_ = 0;
  sum_ = min_ = max_ = 0;
}

double Histogram::percentile(double q) const {
  if (count_ == 0) return 0.0;
  const double clamped = std::clamp(std::isnan(q) ? 0.0 : q, 0.0, 100.0);
  auto rank = static_cast<std::uint64_t>(std::ceil(clamped / 100.0 * static_cast<double>(count_)));
  rank = std::clamp<std::uint64_t>(rank, 1, count_);
  // The extremes are known exactly.
  if (rank == 1) return min_;
  if (rank == count_) return max_;
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < bins_.size(); ++i) {
    seen += bins_[i];
    if (seen >= rank) return std::clamp(representative(i), min_, max_);
  }
  return max_;  // unreachable: the bins add up to count_
}

Histogram::Summary Histogram::summary() const {
  Summary s;
  s.count = count_;
  s.min = min();
  s.max = max();
  s.mean = mean();
  s.p50 = percentile(50);
  s.p90 = percentile(90);
  s.p99 = percentile(99);
  s.p999 = percentile(99.9);
  s.overflow = overflow_;
  s.rejected = rejected_;
  s.relative_error = options_.relative_error;
  s.lowest = options_.lowest;
  return s;
}

std::vector<std::uint64_t> Histogram::counts_in(const std::vector<double>& edges) const {
  if (edges.empty()) return {};
  std::vector<std::uint64_t> out(edges.size() + 1, 0);
  for (std::size_t i = 0; i < bins_.size(); ++i) {
    if (bins_[i] == 0) continue;
    const double r = representative(i);
    // upper_bound: the first edge above r, so [e_j-1, e_j) holds r in out[j].
    const auto j =
        static_cast<std::size_t>(std::upper_bound(edges.begin(), edges.end(), r) - edges.begin());
    out[j] += bins_[i];
  }
  return out;
}

std::size_t Histogram::memory_bytes() const {
  return sizeof(*this) + bins_.capacity() * sizeof(std::uint64_t);
}

std::string Histogram::Summary::to_json() const {
  return "{\"count\": " + std::to_string(count) + ", \"min\": " + json_number(min) +
         ", \"max\": " + json_number(max) + ", \"mean\": " + json_number(mean) + ", \"p50\": " + json_number(p50) +
         ", \"p90\": " + json_number(p90) + ", \"p99\": " + json_number(p99) + ", \"p999\": " + json_number(p999) +
         ", \"overflow\": " + std::to_string(overflow) +
         ", \"rejected\": " + std::to_string(rejected) +
         ", \"relative_error\": " + json_number(relative_error) + ", \"lowest\": " + json_number(lowest) +
         ", \"estimate\": \"fixed-bin histogram\"}";
}

std::string describe(const Histogram::Summary& s, const std::string& unit) {
  char buf[240];
  std::snprintf(buf, sizeof buf,
                "p50 %.3f / p99 %.3f / max %.3f %s (n=%llu, fixed-bin histogram, percentiles "
                "within +-%g %%)",
                s.p50, s.p99, s.max, unit.c_str(), static_cast<unsigned long long>(s.count),
                100.0 * s.relative_error);
  return buf;
}

}  // namespace teleop
