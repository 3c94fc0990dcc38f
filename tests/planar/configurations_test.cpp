// The five beacon configurations of Esteves, Carvalho & Couto 2006, Section IV, with exact
// bearings: every solver recovers the pose to 1e-9 of the scene scale (heading to 1e-9 rad) away
// from the singular set, over seeded random poses, over the paper's grid of the 100 x 100 square,
// in every beacon order.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>
#include <string>
#include <tuple>

#include "planar_testing.hpp"

namespace setloc::planar::testing {
namespace {

constexpr double kRelativeTolerance = 1e-9;
// Poses closer than this * S to the singular set or a beacon are left to
// degenerate_test.cpp: there the fix itself is (rightly) ill-conditioned.
constexpr double kExclusion = 1e-4;

class Configurations : public ::testing::TestWithParam<std::tuple<NamedSolver, Configuration>> {
 protected:
  Solver solve() const { return std::get<0>(GetParam()).solve; }
  const Configuration& configuration() const { return std::get<1>(GetParam()); }
  const Beacons& beacons() const { return configuration().beacons; }
  double scale() const { return scene_scale(beacons()); }

  bool excluded(double x, double y) const {
    return distance_to_singular_set(configuration(), x, y) < kExclusion * scale() ||
           distance_to_nearest_beacon(beacons(), x, y) < kExclusion * scale();
  }

  void expect_recovered(const Bearings& z, const Pose& truth) const {
    const Fix f = solve()(beacons(), z, {});
    ASSERT_EQ(f.status, FixStatus::kOk) << "at (" << truth.x << ", " << truth.y << ")";
    EXPECT_LE(position_error(f, truth), kRelativeTolerance * scale())
        << "at (" << truth.x << ", " << truth.y << ")";
    EXPECT_LE(angle_error(f.theta, truth.theta), kRelativeTolerance)
        << "at (" << truth.x << ", " << truth.y << ")";
    EXPECT_GT(f.theta, -kPi);
    EXPECT_LE(f.theta, kPi);
    EXPECT_GE(f.reliability, 0.0);
  }
};

TEST_P(Configurations, RandomPosesWithExactBearingsAreRecovered) {
  std::mt19937_64 rng(20060621);
  int tested = 0;
  for (int n = 0; n < 20000; ++n) {
    const Pose p = random_pose(rng, 0.0, 100.0);
    if (excluded(p.x, p.y)) continue;
    ++tested;
    expect_recovered(add_turns(exact_bearings(beacons(), p), rng), p);
    if (HasFailure()) return;
  }
  EXPECT_GT(tested, 19000);
}

TEST_P(Configurations, ThePapersGridWithExactBearingsIsRecovered) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> heading(-kPi, kPi);
  for (int i = 0; i <= 200; ++i) {
    for (int j = 0; j <= 200; ++j) {
      const Pose p{0.5 * i, 0.5 * j, heading(rng)};
      if (excluded(p.x, p.y)) continue;
      expect_recovered(exact_bearings(beacons(), p), p);
      if (HasFailure()) return;
    }
  }
}

TEST_P(Configurations, EveryBeaconOrderGivesTheSameFix) {
  std::mt19937_64 rng(31);
  for (int n = 0; n < 500; ++n) {
    const Pose p = random_pose(rng, 0.0, 100.0);
    if (excluded(p.x, p.y)) continue;
    const Bearings z = exact_bearings(beacons(), p);
    std::array<int, 3> order = {0, 1, 2};
    do {
      Beacons b{};
      Bearings zp{};
      for (int k = 0; k < 3; ++k) {
        b[k] = beacons()[order[k]];
        zp[k] = z[order[k]];
      }
      const Fix f = solve()(b, zp, {});
      ASSERT_EQ(f.status, FixStatus::kOk);
      EXPECT_LE(position_error(f, p), kRelativeTolerance * scale());
      EXPECT_LE(angle_error(f.theta, p.theta), kRelativeTolerance);
    } while (std::next_permutation(order.begin(), order.end()));
    if (HasFailure()) return;
  }
}

TEST_P(Configurations, PosesOutsideTheSquareAreRecoveredToo) {
  std::mt19937_64 rng(77);
  int tested = 0;
  for (int n = 0; n < 5000; ++n) {
    const Pose p = random_pose(rng, -1000.0, 1100.0);
    if (excluded(p.x, p.y)) continue;
    // Far away the fix degrades like r^2 / S per radian; the tolerance follows.
    const Gains g = gains(beacons(), p.x, p.y);
    const Fix f = solve()(beacons(), exact_bearings(beacons(), p), {});
    ASSERT_EQ(f.status, FixStatus::kOk);
    EXPECT_LE(position_error(f, p), kRelativeTolerance * scale() + 1e-13 * g.position);
    EXPECT_LE(angle_error(f.theta, p.theta), kRelativeTolerance + 1e-13 * g.heading);
    ++tested;
  }
  EXPECT_GT(tested, 4900);
}

std::string name_of(const ::testing::TestParamInfo<Configurations::ParamType>& info) {
  return std::string(std::get<0>(info.param).name) + "_" + std::get<1>(info.param).name;
}

INSTANTIATE_TEST_SUITE_P(AllSolvers, Configurations,
                         ::testing::Combine(::testing::ValuesIn(kSolvers),
                                            ::testing::ValuesIn(kConfigurations)),
                         name_of);

}  // namespace
}  // namespace setloc::planar::testing
