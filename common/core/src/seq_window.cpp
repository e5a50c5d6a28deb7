#include "teleop/core/seq_window.hpp"

#include <algorithm>

namespace teleop {

bool SeqWindow::test_and_set(std::uint64_t seq) {
  const std::uint64_t bit = std::uint64_t{1} << (seq % 64);
  std::uint64_t& word = bits_[(seq / 64) % bits_.size()];
  const bool was = (word & bit) != 0;
  word |= bit;
  return was;
}

void SeqWindow::clear(std::uint64_t seq) {
  bits_[(seq / 64) % bits_.size()] &= ~(std::uint64_t{1} << (seq % 64));
}

void SeqWindow::restart(std::uint64_t seq, std::int64_t origin_ns) {
  bits_.fill(0);
  started_ = true;
  newest_ = seq;
  newest_origin_ns_ = origin_ns;
  (void)test_and_set(seq);
}

bool SeqWindow::first_seen(std::uint64_t seq, std::int64_t origin_ns) {
  if (!started_) {
    restart(seq, origin_ns);
    return true;
  }
  if (seq > newest_ && origin_ns < newest_origin_ns_) {
    // Newer number, older origin: a late state of the stream before a restart.
    ++too_old_;
    return false;
  }
  if (seq > newest_) {
    if (seq - newest_ >= kWindow) {
      bits_.fill(0);
    } else {
      for (std::uint64_t s = newest_ + 1; s <= seq; ++s) clear(s);  // they left the window
    }
    newest_ = seq;
    newest_origin_ns_ = origin_ns;
    (void)test_and_set(seq);
    return true;
  }
  if (origin_ns > newest_origin_ns_) {
    // At or below the newest, yet derived from something newer: the stream started again.
    ++restarts_;
    restart(seq, origin_ns);
    return true;
  }
  if (newest_ - seq >= kWindow) {
    ++too_old_;
    return false;
  }
  return !test_and_set(seq);
}

}  // namespace teleop
