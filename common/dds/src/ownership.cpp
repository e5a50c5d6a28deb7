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

WriterFollower::WriterFollower(std::string topic, bool exclusive)
    : topic_(std::move(topic)), exclusive_(exclusive) {}

const char* WriterFollower::rule() const {
  return exclusive_ ? "exclusive ownership: the highest-strength writer that is alive and within "
                      "its deadline is obeyed; equal strengths: the lowest GUID"
                    : "SHARED ownership in the QoS profile: the samples of every writer are "
                      "delivered interleaved; set <ownership> EXCLUSIVE (docs/qos.md)";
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
    if (matched_.size() == 1) {
      log::info(topic_, ": one writer matched again (", to_string(matched_.front()), ")");
    } else if (matched_.size() > 1) {
      log_others_locked("writer left");
    }
  }
}

void WriterFollower::delivered(const WriterId& writer, std::string_view source) {
  const std::lock_guard lock(mutex_);
  if (following_ && writer == followed_) {
    if (source != source_) source_ = source;  // a writer does not change its name; cheap anyway
    return;
  }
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
    return;
  }
  ++handovers_;
  if (handovers_ <= kHandoversLogged || handovers_ % kHandoverLogEvery == 0) {
    log::warn(topic_, ": hand-over #", handovers_, " to writer ", to_string(writer), " (source ",
              source_, ") from ", previous, "; ", matched_.size(), " writers matched (", rule(),
              ")", handovers_ == kHandoversLogged ? "; further hand-overs logged 1 in 1000" : "");
  }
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
            ", ignoring ", n, ": ", others, " (", rule(), ")");
}

FollowedWriter WriterFollower::snapshot() const {
  const std::lock_guard lock(mutex_);
  FollowedWriter out;
  if (following_) out.writer = to_string(followed_);
  out.source = source_;
  out.writers = static_cast<int>(matched_.size());
  out.handovers = handovers_;
  for (const WriterId& w : matched_) {
    if (!following_ || w != followed_) out.others.push_back(to_string(w));
  }
  return out;
}

}  // namespace teleop::dds
