#include "setloc/locate/target_error.hpp"

#include <cmath>

namespace setloc {

double target_angle(double target_error, const Interval& r) {
  const Interval e = decimal(target_error);
  if (!(r.lo() > e.hi())) return pi().hi();
  return asin(e / Interval(r.lo())).hi();
}

Interval widen_two_cos(const Interval& a, double t) {
  if (!(t < pi().lo())) return Interval(-2.0, 2.0);
  const Interval angle = acos(a * Interval(0.5));
  if (angle.is_empty()) return Interval::empty();
  const double lo = std::fmax(0.0, (Interval(angle.lo()) - Interval(t)).lo());
  const double hi = std::fmin(pi().hi(), (Interval(angle.hi()) + Interval(t)).hi());
  return intersect(Interval(2.0) * cos(Interval(lo, hi)), Interval(-2.0, 2.0));
}

IVector3 target_widened(const IVector3& a, const DistanceBox& r, double target_error) {
  std::array<double, 3> t;
  for (int k = 0; k < 3; ++k) t[k] = target_angle(target_error, r[k]);
  IVector3 out;
  for (int p = 0; p < 3; ++p) {
    const double sum = (Interval(t[kBeaconPairs[p][0]]) + Interval(t[kBeaconPairs[p][1]])).hi();
    out[p] = widen_two_cos(a[p], sum);
  }
  return out;
}

TargetDistanceSet::TargetDistanceSet(const IVector3& a, const IVector3& d2, double target_error)
    : a_(a), d2_(d2), target_error_(target_error), unwidened_(a, d2) {}

DistanceSet TargetDistanceSet::widened_for(const DistanceBox& r) const {
  return DistanceSet(target_widened(a_, r, target_error_), d2_);
}

sivia::Verdict TargetDistanceSet::test(const DistanceBox& r) const {
  const sivia::Verdict v = widened_for(r).test(r);
  if (v == sivia::Verdict::kInside && unwidened_.test(r) != sivia::Verdict::kInside)
    return sivia::Verdict::kUnknown;
  return v;
}

void TargetDistanceSet::contract(DistanceBox& r) const { widened_for(r).contract(r); }

sivia::Verdict TargetDistanceSet::separate(DistanceBox& r) const {
  const sivia::Verdict v = widened_for(r).separate(r);
  if (v == sivia::Verdict::kInside && unwidened_.test(r) != sivia::Verdict::kInside)
    return sivia::Verdict::kUnknown;
  return v;
}

sivia::Verdict TargetNaturalTest::test(const DistanceBox& r) const {
  const sivia::Verdict v = NaturalDistanceTest(set_->widened_for(r)).test(r);
  if (v == sivia::Verdict::kInside &&
      NaturalDistanceTest(set_->unwidened()).test(r) != sivia::Verdict::kInside)
    return sivia::Verdict::kUnknown;
  return v;
}

}  // namespace setloc
