// Separators: a contraction and a verdict in one pass. separate(x) shrinks x without removing a
// point of X (like a contractor) and classifies what is left (like an inclusion test): kOutside
// when nothing of X is left (x may then be anything, empty included), kInside when every point of
// the contracted x lies in X, kUnknown otherwise (always correct). One object that does both can
// share the work: a projection that has found which constraints hold on the whole box need not
// test those again (the cosine-law separator in tests/sivia/cosine_law.hpp). The name follows
// Jaulin and Desrochers' separators (2014), of which this is the outer half with the verdict.
// Separators run in several threads at once and must not keep mutable state.
#pragma once

#include <concepts>
#include <utility>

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

}  // namespace setloc::sivia
