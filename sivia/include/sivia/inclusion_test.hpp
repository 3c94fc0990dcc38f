// Inclusion tests decide boxes against X: kInside means [x] ⊂ X, kOutside [x] ∩ X = ∅, kUnknown
// is always correct. ImageTest: X = {x : f(x) ∈ [y]} from an inclusion function [f] (f(x) ∈
// [f]([x]) for x in [x]); [f]([x]) ⊂ [y] is inside, [f]([x]) ∩ [y] = ∅ outside (Jaulin & Walter
// 1993; Bouvet & Garcia 2001, §3.1). Tests run in several threads at once and must not keep mutable
// state.
#pragma once

#include <concepts>
#include <cstdint>
#include <tuple>
#include <utility>

#include "sivia/box.hpp"

namespace setloc::sivia {

enum class Verdict : std::uint8_t { kInside, kOutside, kUnknown };

template <class T, int N>
concept InclusionTest = requires(const T& t, const Box<N>& x) {
  { t.test(x) } -> std::same_as<Verdict>;
};

// X = {x : f(x) ∈ [y]}. F is callable as Box<M> f(const Box<N>&). Where f is undefined (an
// empty component) the box is outside; f must be defined on the whole box whenever it returns
// a result inside [y] (the interval core's sqrt, for one, silently drops negative arguments).
template <int N, int M, class F>
class ImageTest {
 public:
  ImageTest(F f, const Box<M>& y) : f_(std::move(f)), y_(y) {}

  Verdict test(const Box<N>& x) const {
    const Box<M> fx = f_(x);
    bool inside = true;
    for (int k = 0; k < M; ++k) {
      if (!fx[k].intersects(y_[k])) return Verdict::kOutside;
      if (!fx[k].subset_of(y_[k])) inside = false;
    }
    return inside ? Verdict::kInside : Verdict::kUnknown;
  }
  const Box<M>& target() const { return y_; }

 private:
  F f_;
  Box<M> y_;
};

template <int N, int M, class F>
ImageTest<N, M, F> image_test(F f, const Box<M>& y) {
  return ImageTest<N, M, F>(std::move(f), y);
}

// X = X_1 ∩ ... ∩ X_n.
template <int N, class... T>
class IntersectionTest {
 public:
  explicit IntersectionTest(T... t) : t_(std::move(t)...) {}
  Verdict test(const Box<N>& x) const {
    return std::apply(
        [&x](const T&... t) {
          bool inside = true;
          bool outside = false;
          ((outside = outside || eval(t, x, &inside)), ...);
          return outside ? Verdict::kOutside : inside ? Verdict::kInside : Verdict::kUnknown;
        },
        t_);
  }

 private:
  template <class U>
  static bool eval(const U& t, const Box<N>& x, bool* inside) {
    const Verdict v = t.test(x);
    if (v != Verdict::kInside) *inside = false;
    return v == Verdict::kOutside;
  }
  std::tuple<T...> t_;
};

// X = X_1 ∪ ... ∪ X_n.
template <int N, class... T>
class UnionTest {
 public:
  explicit UnionTest(T... t) : t_(std::move(t)...) {}
  Verdict test(const Box<N>& x) const {
    return std::apply(
        [&x](const T&... t) {
          bool outside = true;
          bool inside = false;
          ((inside = inside || eval(t, x, &outside)), ...);
          return inside ? Verdict::kInside : outside ? Verdict::kOutside : Verdict::kUnknown;
        },
        t_);
  }

 private:
  template <class U>
  static bool eval(const U& t, const Box<N>& x, bool* outside) {
    const Verdict v = t.test(x);
    if (v != Verdict::kOutside) *outside = false;
    return v == Verdict::kInside;
  }
  std::tuple<T...> t_;
};

template <int N, class... T>
IntersectionTest<N, T...> intersection_test(T... t) {
  return IntersectionTest<N, T...>(std::move(t)...);
}
template <int N, class... T>
UnionTest<N, T...> union_test(T... t) {
  return UnionTest<N, T...>(std::move(t)...);
}

}  // namespace setloc::sivia
