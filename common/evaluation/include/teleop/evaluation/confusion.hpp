#pragma once
// A confusion matrix over the class ids kFirst..kLast: rows the truth, columns the
// prediction. Paper 2's evaluation counts its three gestures (1..3, ConfusionMatrix in
// evaluation.hpp); teleop-monitor counts paper 1's grasp types and paper 2's gestures as a
// HandCommand's grasp_type carries them (0 none .. 9). Pure, header-only.

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace teleop::evaluation {

template <int kFirst, int kLast>
struct BasicConfusionMatrix {
  static_assert(kFirst <= kLast);
  static constexpr std::size_t kClasses = static_cast<std::size_t>(kLast - kFirst + 1);

  /// counts[truth - kFirst][predicted - kFirst].
  std::array<std::array<std::uint64_t, kClasses>, kClasses> counts{};

  /// True when `id` is one of the matrix's classes.
  static constexpr bool contains(int id) { return id >= kFirst && id <= kLast; }

  /// Counts one sample. Ids outside kFirst..kLast are a broken invariant (the caller checks
  /// them with contains() first): aborts with a message naming them.
  void add(int truth, int predicted) {
    if (!contains(truth) || !contains(predicted)) {
      std::fprintf(stderr, "%s:%d: confusion matrix of ids %d..%d given truth %d, predicted %d\n",
                   __FILE__, __LINE__, kFirst, kLast, truth, predicted);
      std::abort();
    }
    ++counts[index(truth)][index(predicted)];
  }
  /// The count of (truth, predicted); 0 for ids outside the matrix.
  std::uint64_t at(int truth, int predicted) const {
    return contains(truth) && contains(predicted) ? counts[index(truth)][index(predicted)] : 0;
  }
  std::uint64_t total() const {
    std::uint64_t t = 0;
    for (const auto& row : counts) {
      for (const std::uint64_t c : row) t += c;
    }
    return t;
  }
  std::uint64_t right() const {
    std::uint64_t r = 0;
    for (std::size_t i = 0; i < kClasses; ++i) r += counts[i][i];
    return r;
  }
  /// 100 * right / total; NaN when empty.
  double accuracy_percent() const {
    const std::uint64_t t = total();
    return t == 0 ? std::numeric_limits<double>::quiet_NaN()
                  : 100.0 * static_cast<double>(right()) / static_cast<double>(t);
  }
  BasicConfusionMatrix& operator+=(const BasicConfusionMatrix& o) {
    for (std::size_t i = 0; i < kClasses; ++i) {
      for (std::size_t j = 0; j < kClasses; ++j) counts[i][j] += o.counts[i][j];
    }
    return *this;
  }

 private:
  static constexpr std::size_t index(int id) { return static_cast<std::size_t>(id - kFirst); }
};

}  // namespace teleop::evaluation
