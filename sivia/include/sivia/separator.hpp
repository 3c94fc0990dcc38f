// Separators: a contraction and a verdict in one pass. separate(x) shrinks x without removing a
// point of X (like a contractor) and classifies what is left (like an inclusion test): kOutside
// when nothing of X is left (x may then be anything, empty included), kInside when every point of
// the contracted x lies in X, kUnknown otherwise (always correct). One object that does both can
// share the work: a projection that has found which constraints hold on the whole box need not
// test those again (setloc::DistanceSet, include/setloc/locate/distance_set.hpp). The name follows
// Jaulin and Desrochers' separators (2014), of which this is the outer half with the verdict.
// Separators run in several threads at once and must not keep mutable state.
#pragma once

#include <algorithm>
#include <array>
#include <concepts>
#include <cstdint>
#include <tuple>
#include <utility>
#include <vector>

#include "sivia/box.hpp"
#include "sivia/contractor.hpp"
#include "sivia/inclusion_test.hpp"

namespace setloc::sivia {

template <class S, int N>
concept Separator = requires(const S& s, Box<N>& x) {
  { s.separate(x) } -> std::same_as<Verdict>;
};

// The separator of a test and a contractor for the same X: contract, then test the contracted
// box, which is what the paver's contract mode does (so paving with it gives the same paving).
template <int N, class Test, class Ctc>
class TestAndContractor {
 public:
  TestAndContractor(Test test, Ctc ctc) : test_(std::move(test)), ctc_(std::move(ctc)) {}
  Verdict separate(Box<N>& x) const {
    ctc_.contract(x);
    if (x.is_empty()) return Verdict::kOutside;
    return test_.test(x);
  }

 private:
  Test test_;
  Ctc ctc_;
};

template <int N, class Test, class Ctc>
TestAndContractor<N, Test, Ctc> separator(Test test, Ctc ctc) {
  return TestAndContractor<N, Test, Ctc>(std::move(test), std::move(ctc));
}

// A test as a separator that contracts nothing: pave_separated() with it is the plain SIVIA.
template <int N, InclusionTest<N> Test>
class TestOnly {
 public:
  explicit TestOnly(Test test) : test_(std::move(test)) {}
  Verdict separate(Box<N>& x) const { return test_.test(x); }

 private:
  Test test_;
};

template <int N, InclusionTest<N> Test>
TestOnly<N, Test> test_only(Test test) {
  return TestOnly<N, Test>(std::move(test));
}

// X = X_1 ∩ ... ∩ X_n, each separated in turn on what the previous ones left, in rounds until a
// round leaves the box as it found it (at most kRounds): a box that a later separator shrank is
// separated again by the earlier ones, so a piece that lies in the hull of X_1 but, once shrunk
// by X_2, in no part of X_1 is proven outside. kInside needs every separator's verdict kInside in
// some round: each was given for a box holding the final one, so it holds for that box too.
// Codac writes this sep1 & sep2.
template <int N, class... S>
class SeparatorIntersection {
 public:
  static constexpr int kRounds = 3;

  explicit SeparatorIntersection(S... s) : s_(std::move(s)...) {}
  Verdict separate(Box<N>& x) const {
    std::array<bool, sizeof...(S)> inside{};
    for (int round = 0; round < kRounds; ++round) {
      const Box<N> before = x;
      const bool outside = std::apply(
          [&](const S&... s) {
            std::size_t i = 0;
            bool out = false;
            ((out = out || step(s, x, &inside[i++])), ...);
            return out;
          },
          s_);
      if (outside) return Verdict::kOutside;
      bool all_inside = true;
      for (const bool b : inside) all_inside = all_inside && b;
      if (all_inside) return Verdict::kInside;
      if (x == before) break;
    }
    return Verdict::kUnknown;
  }

 private:
  template <class U>
  static bool step(const U& s, Box<N>& x, bool* inside) {
    const Verdict v = s.separate(x);
    if (v == Verdict::kOutside || x.is_empty()) return true;
    if (v == Verdict::kInside) *inside = true;
    return false;
  }
  std::tuple<S...> s_;
};

// X = X_1 ∪ ... ∪ X_n: each separated on its own copy of the box, which becomes the hull of what
// they leave. kInside only when a separator proved inside the whole hull (its box is the hull).
template <int N, class... S>
class SeparatorUnion {
 public:
  explicit SeparatorUnion(S... s) : s_(std::move(s)...) {}
  Verdict separate(Box<N>& x) const {
    Box<N> h = Box<N>::empty();
    bool any_inside = false;
    std::apply([&](const S&... s) { (step(s, x, &h, &any_inside), ...); }, s_);
    x = h;
    if (h.is_empty()) return Verdict::kOutside;
    return any_inside ? Verdict::kInside : Verdict::kUnknown;
  }

 private:
  template <class U>
  static void step(const U& s, const Box<N>& x0, Box<N>* h, bool* any_inside) {
    Box<N> y = x0;
    const Verdict v = s.separate(y);
    if (v == Verdict::kOutside || y.is_empty()) return;
    if (v == Verdict::kInside && !*any_inside && y == x0) *any_inside = true;
    *h = h->is_empty() ? y : hull(*h, y);
  }
  std::tuple<S...> s_;
};

template <int N, class... S>
SeparatorIntersection<N, S...> intersection(S... s) {
  return SeparatorIntersection<N, S...>(std::move(s)...);
}
template <int N, class... S>
SeparatorUnion<N, S...> union_of_sets(S... s) {
  return SeparatorUnion<N, S...>(std::move(s)...);
}

// X = the union of the given boxes (not owned; they must outlive the separator). separate() makes
// x the hull of its intersections with them; inside when that hull lies in one box, outside when
// x meets none. test() decides without contracting. A bounding-box tree over the boxes (built
// once, leaves of up to 8) keeps each query to the boxes near x: a later stop's prediction holds
// as many boxes as the candidate had, and every box of its paving asks.
template <int N>
class BoxUnion {
 public:
  explicit BoxUnion(const std::vector<Box<N>>* boxes) : boxes_(boxes) {
    order_.reserve(boxes->size());
    for (std::uint32_t k = 0; k < boxes->size(); ++k)
      if (!(*boxes)[k].is_empty()) order_.push_back(k);
    if (!order_.empty()) build(0, static_cast<std::uint32_t>(order_.size()));
  }

  Verdict test(const Box<N>& x) const {
    bool meets = false, inside = false;
    visit(x, [&](const Box<N>& b) {
      meets = true;
      inside = x.subset_of(b);
      return !inside;
    });
    return inside ? Verdict::kInside : meets ? Verdict::kUnknown : Verdict::kOutside;
  }

  Verdict separate(Box<N>& x) const {
    Box<N> h = Box<N>::empty();
    visit(x, [&](const Box<N>& b) {
      h = hull(h, intersect(x, b));
      return true;
    });
    x = h;
    if (h.is_empty()) return Verdict::kOutside;
    bool inside = false;
    visit(h, [&](const Box<N>& b) {
      inside = h.subset_of(b);
      return !inside;
    });
    return inside ? Verdict::kInside : Verdict::kUnknown;
  }

 private:
  struct Node {
    Box<N> hull;
    std::uint32_t begin, end;  // order_[begin, end) below this node
    std::int32_t left, right;  // children, -1 for a leaf
  };

  // Calls f(b) for every box b meeting x (closed boxes), until f returns false.
  template <class F>
  void visit(const Box<N>& x, F&& f) const {
    if (nodes_.empty() || x.is_empty()) return;
    std::int32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      if (!n.hull.intersects(x)) continue;
      if (n.left < 0) {
        for (std::uint32_t k = n.begin; k < n.end; ++k) {
          const Box<N>& b = (*boxes_)[order_[k]];
          if (b.intersects(x) && !f(b)) return;
        }
        continue;
      }
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }

  // The node over order_[begin, end): its hull, and below 8 boxes a leaf, else two halves split
  // at the median centre along the hull's widest dimension (depth <= log2 of the count).
  std::int32_t build(std::uint32_t begin, std::uint32_t end) {
    const auto id = static_cast<std::int32_t>(nodes_.size());
    nodes_.push_back({Box<N>::empty(), begin, end, -1, -1});
    Box<N> h = Box<N>::empty();
    for (std::uint32_t k = begin; k < end; ++k) h = hull(h, (*boxes_)[order_[k]]);
    nodes_[id].hull = h;
    if (end - begin <= 8) return id;
    int dim = 0;
    for (int k = 1; k < N; ++k)
      if (h[k].width() > h[dim].width()) dim = k;
    const std::uint32_t mid = begin + (end - begin) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                     [&](std::uint32_t a, std::uint32_t b) {
                       return (*boxes_)[a][dim].mid() < (*boxes_)[b][dim].mid();
                     });
    const std::int32_t left = build(begin, mid);
    const std::int32_t right = build(mid, end);
    nodes_[id].left = left;
    nodes_[id].right = right;
    return id;
  }

  const std::vector<Box<N>>* boxes_;
  std::vector<std::uint32_t> order_;
  std::vector<Node> nodes_;
};

}  // namespace setloc::sivia
