#include "teleop/calibration/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "teleop/core/error.hpp"
#include "teleop/core/file.hpp"

namespace teleop::calibration {
namespace {

/// Linear-interpolated percentile `q` (0..100) of sorted `v`.
double percentile(const std::vector<double>& v, double q) {
  const double pos = q / 100.0 * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (pos - static_cast<double>(i)) * (v[j] - v[i]);
}

std::string number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", v);
  return buffer;
}

}  // namespace

double protocol_duration_s() {
  double t = 0.0;
  for (const Step& s : kProtocol) t += s.duration_s;
  return t;
}

std::size_t step_at(double t_s) {
  double end = 0.0;
  for (std::size_t i = 0; i < kProtocol.size(); ++i) {
    end += kProtocol[i].duration_s;
    if (t_s < end) return i;
  }
  return kProtocol.size() - 1;
}

std::vector<std::size_t> Result::unmoved() const {
  std::vector<std::size_t> out;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    if (!channels[c].moved && !channels[c].absent) out.push_back(c);
  }
  return out;
}

std::vector<std::size_t> Result::absent() const {
  std::vector<std::size_t> out;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    if (channels[c].absent) out.push_back(c);
  }
  return out;
}

std::vector<mapping::Range> Result::ranges() const {
  std::vector<mapping::Range> out;
  for (const ChannelResult& c : channels) out.push_back(c.range);
  return out;
}

Result compute(const std::vector<std::vector<double>>& samples,
               const std::vector<mapping::Range>& previous, const Options& options,
               const std::vector<std::size_t>& channels) {
  if (!(options.low_percentile >= 0.0 && options.low_percentile < options.high_percentile &&
        options.high_percentile <= 100.0)) {
    throw Error("calibration: percentiles must satisfy 0 <= low < high <= 100, got " +
                number(options.low_percentile) + " and " + number(options.high_percentile));
  }
  if (!(options.min_span > 0.0)) throw Error("calibration: min_span must be > 0");
  const std::size_t n = previous.size();
  // value k of a sample -> its channel
  std::vector<std::size_t> channel_of = channels;
  if (channel_of.empty()) {
    for (std::size_t c = 0; c < n; ++c) channel_of.push_back(c);
  }
  std::vector<bool> fed(n, false);
  for (const std::size_t c : channel_of) {
    if (c >= n || fed[c]) {
      throw Error("calibration: channel " + std::to_string(c) + " is " +
                  (c >= n ? "beyond the " + std::to_string(n) + " channels" : "given twice"));
    }
    fed[c] = true;
  }
  const std::size_t width = channel_of.size();
  std::vector<std::vector<double>> per_channel(n);
  Result result;
  for (const auto& s : samples) {
    if (s.size() != width || !std::all_of(s.begin(), s.end(), [](double v) {
          return std::isfinite(v);
        })) {
      continue;
    }
    for (std::size_t k = 0; k < width; ++k) per_channel[channel_of[k]].push_back(s[k]);
    ++result.samples;
  }
  if (result.samples == 0) {
    throw Error("calibration: no usable sample (" + std::to_string(samples.size()) +
                " samples, none with " + std::to_string(width) + " finite values)");
  }
  for (std::size_t c = 0; c < n; ++c) {
    ChannelResult ch;
    if (!fed[c]) {
      ch.absent = true;
      ch.moved = false;
      ch.seen = ch.range = previous[c];
      result.channels.push_back(ch);
      continue;
    }
    std::vector<double>& v = per_channel[c];
    std::sort(v.begin(), v.end());
    ch.seen = {percentile(v, options.low_percentile), percentile(v, options.high_percentile)};
    ch.moved = ch.seen.max - ch.seen.min >= options.min_span;
    ch.range = ch.moved ? ch.seen : previous[c];
    result.channels.push_back(ch);
  }
  return result;
}

void write_file(const std::string& path, const Result& result, const Options& options,
                const Provenance& provenance) {
  std::ostringstream y;
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char created[32];
  std::strftime(created, sizeof created, "%Y-%m-%dT%H:%M:%SZ", &tm);
  const auto list = [&](auto get) {
    std::string s = "[";
    for (std::size_t c = 0; c < result.channels.size(); ++c) {
      s += (c ? ", " : "") + number(get(result.channels[c]));
    }
    return s + "]";
  };
  std::string unmoved;
  for (std::size_t c : result.unmoved()) unmoved += (unmoved.empty() ? "" : ", ") + std::to_string(c);
  std::string absent;
  for (std::size_t c : result.absent()) absent += (absent.empty() ? "" : ", ") + std::to_string(c);
  y << "# Glove calibration written by teleop-calibrate (docs/calibration.md).\n"
    << "# Use: teleop-mapper --calibration " << provenance.user
    << " (or --calibration FILE); the calibration section replaces the nominal 0..255.\n"
    << "user: \"" << provenance.user << "\"\n"
    << "created: \"" << created << "\"\n"
    << "source: \"" << provenance.source << "\"\n"
    << "samples: " << result.samples << "\n"
    << "percentiles: [" << number(options.low_percentile) << ", "
    << number(options.high_percentile) << "]\n"
    << "min_span: " << number(options.min_span) << "\n"
    << "# Channels that barely moved keep their previous range; check them and rerun.\n"
    << "unmoved_channels: [" << unmoved << "]\n"
    << (absent.empty() ? std::string()
                       : "# Channels the glove does not have (its samples lack them): " + absent +
                             "; they keep their previous range.\n")
    << "calibration:\n"
    << "  x_min: " << list([](const ChannelResult& c) { return c.range.min; }) << "\n"
    << "  x_max: " << list([](const ChannelResult& c) { return c.range.max; }) << "\n";
  const std::string text = y.str();

  const std::filesystem::path p(path);
  std::error_code ec;
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path(), ec);
  write_file_atomic(path, text);
}

}  // namespace teleop::calibration
