#include "teleop/dds/ownership.hpp"

#include <algorithm>
#include <cstdio>

#include "teleop/core/log.hpp"

namespace teleop::dds {

namespace {
// Hand-overs logged one by one; past this, one line in every kHandoverLogEvery (a SHARED
// reader between two live writers changes writer at almost every sample).
constexpr std::uint64_t kHandoversLogged = 20;
constexpr std::uint64_t kHandoverLogEvery = 1000;
}  // namespace

std::string to_string(const WriterId& id) {
  if (std::all_of(id.begin(), id.end(), [](std::uint8_t b) { return b == 0; })) return "none";
  std::string out;
  char buf[4];
  for (std::size_t i = 0; i < 12; ++i) {
    std::snprintf(buf, sizeof buf, i == 0 ? "%02x" : ".%02x", static_cast<unsigned>(id[i]));
    out += buf;
  }
  out += '|';
  for (std::size_t i = 12; i < 16; ++i) {
    std::snprintf(buf, sizeof buf, i == 12 ? "%x" : ".%x", static_cast<unsigned>(id[i]));
    out += buf;
  }
  return out;
}

WriterFollower::WriterFollower(std::string topic, bool exclusive, std::int64_t confirm_ns)
    : topic_(std::move(topic)),
      exclusive_(exclusive),
      confirm_ns_(confirm_ns),
      rule_(make_rule()) {}

std::string WriterFollower::make_rule() const {
  const std::string confirm = std::to_string(confirm_ns_ / 1'000'000) + " ms";
  if (confirm_ns_ > 0) {
    return exclusive_ ? "exclusive ownership: the highest-strength writer that is alive and within "
                        "its deadline is obeyed, equal strengths: the lowest GUID; a new one once "
                        "it was the only one for " +
                            confirm
                      : "SHARED ownership in the QoS profile: the first writer is obeyed until it "
                        "was silent for " +
                            confirm +
                            " while another published; set <ownership> EXCLUSIVE for strengths "
                            "(docs/qos.md)";
  }
  return exclusive_ ? "exclusive ownership: the highest-strength writer that is alive and within "
                      "its deadline is obeyed; equal strengths: the lowest GUID"
                    : "SHARED ownership: the samples of every writer are delivered interleaved";
}

void WriterFollower::matched(const WriterId& writer, bool added) {
  const std::lock_guard lock(mutex_);
  const auto it = std::find(matched_.begin(), matched_.end(), writer);
  if (added) {
    if (it != matched_.end()) return;
    matched_.push_back(writer);
    if (matched_.size() > 1) log_others_locked("writer matched");
  } else {
    if (it == matched_.end()) return;
    matched_.erase(it);
    if (following_ && writer == followed_) followed_left_ = true;
    if (matched_.size() == 1) {
      log::info(topic_, ": one writer matched again (", to_string(matched_.front()), ")");
    } else if (matched_.size() > 1) {
      log_others_locked("writer left");
    }
  }
}

bool WriterFollower::delivered(const WriterId& writer, std::string_view source,
                               std::int64_t now_ns) {
  const std::lock_guard lock(mutex_);
  if (following_ && writer == followed_) {
    if (source != source_) source_ = source;  // a writer does not change its name; cheap anyway
    has_candidate_ = false;                   // the followed writer is alive: no hand-over pending
    return true;
  }
  if (following_ && confirm_ns_ > 0 && !followed_left_) {  // gone: no one to wait for
    if (!has_candidate_ || writer != candidate_) {
      has_candidate_ = true;
      candidate_ = writer;
      candidate_since_ns_ = now_ns;
    }
    if (now_ns - candidate_since_ns_ < confirm_ns_) {
      ++held_back_;
      return false;
    }
  }
  has_candidate_ = false;
  followed_left_ = false;
  const std::string previous = following_ ? to_string(followed_) + " (source " + source_ + ")" : "";
  const bool first = !following_;
  following_ = true;
  followed_ = writer;
  source_ = source;
  if (first) {
    if (matched_.size() > 1) {
      log_others_locked("first command");
    } else if (exclusive_) {
      log::info(topic_, ": following writer ", to_string(writer), " (source ", source_, ")");
    }
    return true;
  }
  ++handovers_;
  if (handovers_ <= kHandoversLogged || handovers_ % kHandoverLogEvery == 0) {
    log::warn(topic_, ": hand-over #", handovers_, " to writer ", to_string(writer), " (source ",
              source_, ") from ", previous, "; ", matched_.size(), " writers matched (", rule(),
              ")", handovers_ == kHandoversLogged ? "; further hand-overs logged 1 in 1000" : "");
  }
  return true;
}

void WriterFollower::log_others_locked(const char* what) const {
  std::string others;
  std::size_t n = 0;
  for (const WriterId& w : matched_) {
    if (following_ && w == followed_) continue;
    others += (n++ == 0 ? "" : ", ") + to_string(w);
  }
  const std::string followed =
      following_ ? "following writer " + to_string(followed_) + " (source " + source_ + ")"
                 : std::string("following none yet");
  log::warn(topic_, ": ", matched_.size(), " writers matched (", what, "); ", followed,
            ", ignoring ", n, ": ", others, " (", rule_, ")");
}

FollowedWriter WriterFollower::snapshot() const {
  const std::lock_guard lock(mutex_);
  FollowedWriter out;
  if (following_) out.writer = to_string(followed_);
  out.source = source_;
  out.writers = static_cast<int>(matched_.size());
  out.handovers = handovers_;
  out.held_back = held_back_;
  for (const WriterId& w : matched_) {
    if (!following_ || w != followed_) out.others.push_back(to_string(w));
  }
  return out;
}

}  // namespace teleop::dds
