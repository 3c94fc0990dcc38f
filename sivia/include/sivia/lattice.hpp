// The bisection tree of [x0]: level t cuts the dimension of largest nominal width w0_k 2^-d_k
// (lowest k on ties), so all pavings of [x0] use one fixed k-d tree. A cell [lo, hi] is cut at
// lo + ratio (hi - lo); for ratio 1/2 at lo0 + w0 (2i + 1) 2^-(d+1), one monotone formula per
// lattice point, so the cells of a level tile [x0] and neighbours share faces bit for bit.
// Canonical order: depth first, a parent before its subtree, lower half first (PathKey, less).
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <compare>
#include <cstdint>

#include "setloc/error.hpp"
#include "setloc/interval.hpp"
#include "sivia/box.hpp"
#include "sivia/cell.hpp"

namespace setloc::sivia {

// The cuts from the root to a cell, the first cut in the most significant bit.
template <int N>
struct PathKey {
  static constexpr int kWords = (kMaxCellDepth * N + 63) / 64;
  std::array<std::uint64_t, kWords> bits{};
  int level = 0;
  friend auto operator<=>(const PathKey&, const PathKey&) = default;
};

// Number of leading cuts two keys share (the level of the cells' lowest common ancestor).
template <int N>
int common_prefix(const PathKey<N>& a, const PathKey<N>& b) {
  const int limit = std::min(a.level, b.level);
  for (int w = 0; w < PathKey<N>::kWords; ++w) {
    const std::uint64_t diff = a.bits[w] ^ b.bits[w];
    if (diff != 0) return std::min(limit, 64 * w + std::countl_zero(diff));
  }
  return limit;
}

template <int N>
class Lattice {
 public:
  static constexpr int kMaxLevels = kMaxCellDepth * N;

  // The tree of [0, 1]^N, built once (a default Paving holds one, and most are overwritten).
  Lattice() : Lattice(unit()) {}
  explicit Lattice(const Box<N>& initial, double ratio = 0.5) : x0_(initial), ratio_(ratio) {
    if (initial.is_empty() || !initial.is_bounded())
      throw InvalidInput("sivia::Lattice", "the initial box must be non-empty and bounded");
    if (!(ratio > 0.0 && ratio < 1.0))
      throw InvalidInput("sivia::Lattice", "the bisection ratio must lie in (0, 1)");
    inv_pow2_[0] = 1.0;
    for (int d = 1; d <= kMaxCellDepth + 1; ++d) inv_pow2_[d] = 0.5 * inv_pow2_[d - 1];  // exact
    for (int k = 0; k < N; ++k) {
      lo0_[k] = initial[k].lo();
      hi0_[k] = initial[k].hi();
      w0_[k] = hi0_[k] - lo0_[k];
      if (!std::isfinite(w0_[k]))
        throw InvalidInput("sivia::Lattice", "the initial box is too wide for doubles");
    }
    std::array<std::uint8_t, N> d{};
    int t = 0;
    for (;; ++t) {
      depths_[t] = d;
      int best = -1;
      for (int k = 0; k < N; ++k) {
        if (d[k] >= kMaxCellDepth || !(w0_[k] > 0.0)) continue;
        if (best < 0 || w0_[k] * inv_pow2_[d[k]] > w0_[best] * inv_pow2_[d[best]]) best = k;
      }
      if (best < 0) break;
      split_[t] = static_cast<std::int8_t>(best);
      bitpos_[best][d[best]] = static_cast<std::uint8_t>(t);
      ++d[best];
    }
    levels_ = t;
    for (int k = 0; k < N; ++k) cuts_[k] = d[k];
  }

  const Box<N>& initial() const { return x0_; }
  double ratio() const { return ratio_; }
  // Number of levels the tree has (every dimension at depth 31, or of zero width).
  int levels() const { return levels_; }
  // The dimension cut at a level, -1 at and past the last level.
  int split_dim(int level) const { return level < levels_ ? split_[level] : -1; }
  // Whether the cell is a node of this tree (its depth vector is its level's).
  bool on_schedule(const Cell<N>& c) const {
    const int t = c.level();
    if (t > levels_) return false;
    for (int k = 0; k < N; ++k)
      if (c.depth(k) != depths_[t][k]) return false;
    return true;
  }

  // The node at `level` on the path from the root to c (level <= c.level(), c on the schedule).
  Cell<N> ancestor(const Cell<N>& c, int level) const {
    Cell<N> a;
    for (int k = 0; k < N; ++k) a.code[k] = c.code[k] >> (c.depth(k) - depths_[level][k]);
    return a;
  }

  // The interval dimension k of a cell with heap code `code` covers.
  Interval bounds(int k, std::uint32_t code) const {
    const int d = std::bit_width(code) - 1;
    if (ratio_ == 0.5) {
      const std::uint64_t i = code - (1u << d);
      return {at(k, i, d), at(k, i + 1, d)};
    }
    double lo = lo0_[k];
    double hi = hi0_[k];
    for (int b = d - 1; b >= 0; --b) {
      const double c = cut_of(lo, hi);
      if ((code >> b) & 1u) {
        lo = c;
      } else {
        hi = c;
      }
    }
    return {lo, hi};
  }
  // Where dimension k of that cell is cut: the upper bound of its lower half. `b` must be
  // bounds(k, code).
  double cut(int k, std::uint32_t code, const Interval& b) const {
    if (ratio_ == 0.5) {
      const int d = std::bit_width(code) - 1;
      const std::uint64_t i = code - (1u << d);
      return at(k, 2 * i + 1, d + 1);
    }
    return cut_of(b.lo(), b.hi());
  }
  Box<N> box(const Cell<N>& c) const {
    Box<N> b;
    for (int k = 0; k < N; ++k) b[k] = bounds(k, c.code[k]);
    return b;
  }
  // The cell of this tree at `level` whose box holds the point p (clamped into [x0]).
  Cell<N> locate(const Point<N>& p, int level) const {
    Cell<N> c = Cell<N>::root();
    for (int t = 0; t < std::min(level, levels_); ++t) {
      const int k = split_[t];
      const Interval b = bounds(k, c.code[k]);
      c = c.child(k, p[k] >= cut(k, c.code[k], b) ? 1 : 0);
    }
    return c;
  }

  // Level of the lowest common ancestor of two cells of this tree.
  int common_level(const Cell<N>& a, const Cell<N>& b) const {
    int t = std::min(a.level(), b.level());
    for (int k = 0; k < N; ++k) {
      const int da = a.depth(k);
      const int db = b.depth(k);
      const int m = std::min(da, db);
      const std::uint32_t diff = (a.index(k) >> (da - m)) ^ (b.index(k) >> (db - m));
      const int agree = m - std::bit_width(diff);  // leading index bits the two share
      if (agree < cuts_[k]) t = std::min(t, static_cast<int>(bitpos_[k][agree]));
    }
    return t;
  }
  // The half (0 lower, 1 upper) the path to c takes at `level` < c.level().
  int path_bit(const Cell<N>& c, int level) const {
    const int k = split_[level];
    return static_cast<int>((c.index(k) >> (c.depth(k) - 1 - depths_[level][k])) & 1u);
  }
  // The canonical order, key(a) < key(b), without building keys.
  bool less(const Cell<N>& a, const Cell<N>& b) const {
    const int t = common_level(a, b);
    const int la = a.level();
    if (t == la) return la < b.level();
    if (t == b.level()) return false;
    return path_bit(a, t) < path_bit(b, t);
  }

  PathKey<N> key(const Cell<N>& c) const {
    PathKey<N> key;
    for (int k = 0; k < N; ++k) {
      const int d = c.depth(k);
      const std::uint32_t i = c.index(k);
      for (int j = 0; j < d; ++j) {
        if (((i >> (d - 1 - j)) & 1u) == 0) continue;
        const int t = bitpos_[k][j];
        key.bits[t / 64] |= std::uint64_t{1} << (63 - t % 64);
      }
      key.level += d;
    }
    return key;
  }

 private:
  // Lattice point j 2^-d of dimension k (ratio 1/2).
  double at(int k, std::uint64_t j, int d) const {
    if (j == 0) return lo0_[k];
    if (j == (std::uint64_t{1} << d)) return hi0_[k];
    const double v = lo0_[k] + w0_[k] * (static_cast<double>(j) * inv_pow2_[d]);
    return v < hi0_[k] ? v : hi0_[k];
  }
  double cut_of(double lo, double hi) const { return std::clamp(lo + ratio_ * (hi - lo), lo, hi); }

  static const Lattice& unit() {
    static const Lattice u(Box<N>::filled(Interval(0.0, 1.0)));
    return u;
  }

  Box<N> x0_;
  double ratio_;
  std::array<double, N> lo0_{}, hi0_{}, w0_{};
  std::array<double, kMaxCellDepth + 2> inv_pow2_{};
  int levels_ = 0;
  std::array<std::int8_t, kMaxLevels + 1> split_{};
  std::array<std::array<std::uint8_t, N>, kMaxLevels + 1> depths_{};
  std::array<std::array<std::uint8_t, kMaxCellDepth>, N> bitpos_{};  // level of each cut
  std::array<int, N> cuts_{};  // cuts each dimension gets in the whole tree
};

}  // namespace setloc::sivia
