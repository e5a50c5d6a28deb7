#include "check.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>

#include "teleop/core/error.hpp"
#include "teleop/core/time.hpp"
#include "teleop/gloves/glove_model.hpp"
#include "teleop/wrist/wrist_check.hpp"

namespace teleop::session::detail {
namespace {

/// Receive times and stamps may stray this far outside the span (the recorder's clock read
/// just before or after a row, network latency): more is a bad value, not jitter.
constexpr std::int64_t kToleranceNs = kNsPerS;
constexpr std::uint64_t kReportedPerKind = 3;

std::int64_t sat_add(std::int64_t a, std::int64_t b) {
  std::int64_t r = 0;
  if (__builtin_add_overflow(a, b, &r)) {
    return b > 0 ? std::numeric_limits<std::int64_t>::max()
                 : std::numeric_limits<std::int64_t>::min();
  }
  return r;
}
std::int64_t sat_sub(std::int64_t a, std::int64_t b) {
  std::int64_t r = 0;
  if (__builtin_sub_overflow(a, b, &r)) {
    return b < 0 ? std::numeric_limits<std::int64_t>::max()
                 : std::numeric_limits<std::int64_t>::min();
  }
  return r;
}

/// a - b in ns, for a message: exact while it fits an int64, and no overflow (undefined
/// behaviour) when it does not: two corrupt times 9e18 and -9e18 are 1.8e19 ns apart.
double difference(std::int64_t a, std::int64_t b) {
  std::int64_t r = 0;
  if (!__builtin_sub_overflow(a, b, &r)) return static_cast<double>(r);
  return static_cast<double>(a) - static_cast<double>(b);
}

std::string seconds(double ns) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.3f s", ns * 1e-9);
  return buffer;
}
std::string millis(double ns) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.3f ms", ns * 1e-6);
  return buffer;
}

struct SourceState {
  std::int64_t first_stamp = 0;
  std::int64_t first_recv = 0;
  std::int64_t prev_stamp = 0;
  std::size_t first_line = 0;
  std::size_t prev_line = 0;
};

}  // namespace

SeqCounter::Result SeqCounter::count(TopicSummary& sum, const std::string& source,
                                     std::uint64_t seq, std::int64_t recv_ns) {
  if (sum.samples == 0) sum.first_recv_ns = recv_ns;
  sum.last_recv_ns = recv_ns;
  ++sum.samples;
  auto [it, first] = last_seq_.try_emplace(source, seq);
  if (first) {
    ++sum.sources;
    return {Event::kFirst, 0};
  }
  const std::uint64_t last = it->second;
  it->second = seq;
  if (seq == last + 1) return {Event::kNext, last};
  if (seq > last) {
    sum.lost += seq - last - 1;
    ++sum.gaps;
    return {Event::kGap, last};
  }
  if (seq == last) {
    ++sum.duplicates;
    return {Event::kDuplicate, last};
  }
  ++sum.restarts;
  return {Event::kRestart, last};
}

void Anomalies::note(const std::string& kind, std::size_t line, const std::string& what) {
  if (++counts_[kind] <= kReportedPerKind) {
    messages_.push_back(path_ + ":" + std::to_string(line) + ": " + what);
  }
}

std::vector<std::string> Anomalies::finish() const {
  std::vector<std::string> out = messages_;
  for (const auto& [kind, n] : counts_) {
    if (n > kReportedPerKind) {
      out.push_back(path_ + ": " + std::to_string(n - kReportedPerKind) + " more " + kind);
    }
  }
  return out;
}

void check_timeline(const std::string& path, const std::optional<Manifest>& manifest,
                    const std::vector<RecordedHeader*>& rows, TopicSummary& sum,
                    Anomalies& anomalies) {
  if (rows.empty()) return;
  std::int64_t min_recv = rows.front()->recv_ns;
  std::int64_t max_recv = min_recv;
  for (const RecordedHeader* h : rows) {
    min_recv = std::min(min_recv, h->recv_ns);
    max_recv = std::max(max_recv, h->recv_ns);
  }
  // The span: the manifest's (its end is the last receive time while still recording), or
  // without a manifest the file's own receive times.
  const std::int64_t start = manifest ? manifest->start_ns : min_recv;
  const std::int64_t end = manifest ? manifest->end_ns.value_or(max_recv) : max_recv;
  const std::string span_text =
      manifest
          ? "the span of " + manifest->path + " (start_ns " + std::to_string(manifest->start_ns) +
                (manifest->end_ns ? ", duration " + seconds(difference(end, start)) + ")"
                                  : ", still recording: up to the last row)")
          : "the span of the file's recv_ns (" + seconds(difference(end, start)) + ")";
  const std::int64_t lo = sat_sub(start, kToleranceNs);
  const std::int64_t hi = sat_add(end, kToleranceNs);

  SeqCounter counter;
  std::map<std::string, SourceState> sources;
  const std::int64_t recv0 = rows.front()->recv_ns;
  // The latest replay time: the span's end, or the last receive time when a row came after
  // it (by less than the tolerance, checked below).
  const std::int64_t last_offset =
      std::max<std::int64_t>(0, sat_sub(std::max(end, max_recv), recv0));
  std::int64_t prev_recv = recv0;
  std::size_t prev_line = rows.front()->line;
  std::int64_t prev_replay = 0;
  for (RecordedHeader* h : rows) {
    if (h->recv_ns < lo || h->recv_ns > hi) {
      throw InputError(path, h->line,
                       "column 'recv_ns': got '" + std::to_string(h->recv_ns) +
                           "', expected a receive time within " + span_text);
    }
    if (h->recv_ns < prev_recv) {
      anomalies.note("receive times going back", h->line,
                     "recv_ns goes back by " + millis(difference(prev_recv, h->recv_ns)) +
                         " from line " + std::to_string(prev_line) +
                         " (the recorder's clock was stepped?)");
    }
    prev_recv = h->recv_ns;
    prev_line = h->line;

    const auto seq = counter.count(sum, h->source, h->seq, h->recv_ns);
    if (seq.event == SeqCounter::Event::kDuplicate) {
      anomalies.note("repeated seq numbers", h->line,
                     "seq " + std::to_string(h->seq) + " of source '" + h->source +
                         "' repeats the previous one (counted as a duplicate, not a loss)");
    } else if (seq.event == SeqCounter::Event::kRestart) {
      anomalies.note("seq restarts", h->line,
                     "seq of source '" + h->source + "' goes back from " +
                         std::to_string(seq.previous) + " to " + std::to_string(h->seq) +
                         " (a restarted publisher; counting starts again)");
    }

    auto [it, first] = sources.try_emplace(h->source);
    SourceState& s = it->second;
    if (first) {
      s = {h->stamp_ns, h->recv_ns, h->stamp_ns, h->line, h->line};
      if (sources.size() == 2) {
        anomalies.note("further sources", h->line,
                       "a second source '" + h->source + "' in this file (the first is '" +
                           sources.begin()->first +
                           "'): each is timed from its own first "
                           "sample");
      }
    }
    // Where this stamp puts the sample on the recorder's clock.
    const std::int64_t from_first = sat_sub(h->stamp_ns, s.first_stamp);
    const std::int64_t at = sat_add(s.first_recv, from_first);
    if (at < lo || at > hi) {
      throw InputError(path, h->line,
                       "column 'stamp_ns': got '" + std::to_string(h->stamp_ns) + "', " +
                           seconds(difference(h->stamp_ns, s.first_stamp)) +
                           " from the first stamp of source '" + h->source + "' (line " +
                           std::to_string(s.first_line) + "): expected a stamp within " +
                           span_text);
    }
    // Saturated, the offset keeps its sign (std::abs of the int64 minimum would overflow).
    const std::int64_t off = sat_sub(at, h->recv_ns);
    if (h->stamp_ns < s.prev_stamp) {
      anomalies.note("stamps going back", h->line,
                     "stamp_ns goes back by " + millis(difference(s.prev_stamp, h->stamp_ns)) +
                         " from line " + std::to_string(s.prev_line) + " (source '" + h->source +
                         "'); a replay publishes it right after that line");
    } else if (off > kToleranceNs || off < -kToleranceNs) {
      anomalies.note("stamps off their receive time", h->line,
                     "stamp_ns is " + seconds(difference(at, h->recv_ns)) +
                         " off its receive time, counted from its source's first sample (line " +
                         std::to_string(s.first_line) + "): a clock step or a bad stamp");
    }
    s.prev_stamp = h->stamp_ns;
    s.prev_line = h->line;
    h->replay_ns = std::clamp(sat_sub(at, recv0), prev_replay, last_offset);
    prev_replay = h->replay_ns;
  }
}

namespace {
std::string glove_problem(const RecordedGlove& g) {
  return gloves::check_glove_values(static_cast<gloves::GloveKind>(g.model), g.values);
}
}  // namespace

void check_glove_values(Recording<RecordedGlove>& rec) {
  Anomalies anomalies(rec.path);
  for (const RecordedGlove& g : rec.samples) {
    const std::string problem = glove_problem(g);
    if (problem.empty()) continue;
    ++rec.summary.refused;
    anomalies.note("glove samples out of their model's range", g.header.line,
                   problem + ": a glove source refuses it (a replay drops it)");
  }
  const std::vector<std::string> notes = anomalies.finish();
  rec.warnings.insert(rec.warnings.end(), notes.begin(), notes.end());
}

void refuse_refused_gloves(const Recording<RecordedGlove>& rec) {
  if (rec.summary.refused == 0) return;
  for (const RecordedGlove& g : rec.samples) {
    const std::string problem = glove_problem(g);
    if (problem.empty()) continue;
    throw InputError(rec.path, g.header.line,
                     problem + ": " + std::to_string(rec.summary.refused) + " glove sample" +
                         (rec.summary.refused == 1 ? " is" : "s are") +
                         " out of their model's range in this file (a glove source publishes "
                         "none of them)");
  }
}

namespace {
std::string wrist_problem(const RecordedWrist& w) {
  return wrist::check_wrist_pose(w.position, w.orientation);
}
}  // namespace

void check_wrist_values(Recording<RecordedWrist>& rec) {
  Anomalies anomalies(rec.path);
  for (const RecordedWrist& w : rec.samples) {
    const std::string problem = wrist_problem(w);
    if (problem.empty()) continue;
    ++rec.summary.refused;
    anomalies.note("wrist samples that are no wrist pose", w.header.line,
                   "wrist sample " + problem + ": a wrist source refuses it (a replay drops it)");
  }
  const std::vector<std::string> notes = anomalies.finish();
  rec.warnings.insert(rec.warnings.end(), notes.begin(), notes.end());
}

void refuse_refused_wrists(const Recording<RecordedWrist>& rec) {
  if (rec.summary.refused == 0) return;
  for (const RecordedWrist& w : rec.samples) {
    const std::string problem = wrist_problem(w);
    if (problem.empty()) continue;
    throw InputError(rec.path, w.header.line,
                     "wrist sample " + problem + ": " + std::to_string(rec.summary.refused) +
                         " wrist sample" + (rec.summary.refused == 1 ? " is" : "s are") +
                         " no wrist pose in this file (a wrist source publishes none of them)");
  }
}

}  // namespace teleop::session::detail
