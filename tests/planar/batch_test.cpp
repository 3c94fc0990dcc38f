// The batch entry points give, fix for fix, the bits of the single-fix
// solvers: on random scenes by the hundred thousand, on every edge case the
// single solvers leave their fast path for, at every lane position, and for
// every batch length around the vector width.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <limits>
#include <ostream>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "planar_testing.hpp"
#include "setloc/error.hpp"

namespace setloc::planar::testing {
namespace {

using BatchSolver = void (*)(const Beacons&, std::span<const Bearings>, std::span<Fix>,
                             const FixOptions&);

struct NamedBatch {
  const char* name;
  BatchSolver batch;
  Solver single;
};

const NamedBatch kBatches[] = {{"Ggt", &ggt_batch, &ggt}, {"Total", &total_batch, &total}};

void PrintTo(const NamedBatch& b, std::ostream* os) { *os << b.name; }

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// "" when the two fixes are the same bits, else what differs.
std::string difference(const Fix& a, const Fix& b) {
  std::string d;
  if (a.status != b.status)
    d += std::string(" status ") + to_string(a.status) + "/" + to_string(b.status);
  if (bits(a.x) != bits(b.x)) d += " x " + std::to_string(a.x) + "/" + std::to_string(b.x);
  if (bits(a.y) != bits(b.y)) d += " y " + std::to_string(a.y) + "/" + std::to_string(b.y);
  if (bits(a.theta) != bits(b.theta)) {
    d += " theta " + std::to_string(a.theta) + "/" + std::to_string(b.theta);
  }
  if (bits(a.reliability) != bits(b.reliability)) d += " reliability";
  return d;
}

class Batch : public ::testing::TestWithParam<NamedBatch> {
 protected:
  // Solves z in one batch and one by one; returns how many fixes were kOk.
  static int expect_same_bits(const Beacons& b, const std::vector<Bearings>& z,
                              const FixOptions& options, const std::string& what) {
    std::vector<Fix> fixes(z.size());
    GetParam().batch(b, z, fixes, options);
    int ok = 0;
    for (std::size_t n = 0; n < z.size(); ++n) {
      const Fix single = GetParam().single(b, z[n], options);
      EXPECT_EQ(difference(fixes[n], single), "") << what << ", fix " << n;
      ok += single.status == FixStatus::kOk;
    }
    return ok;
  }
};

TEST_P(Batch, RandomScenesGiveTheSingleFixesBitForBit) {
  std::mt19937_64 rng(20261213);
  std::uniform_real_distribution<double> coord(-100.0, 100.0);
  std::uniform_real_distribution<double> noise(-0.01, 0.01);
  std::uniform_int_distribution<int> length(0, 64);
  int fixes = 0, ok = 0;
  for (int scene = 0; scene < 4000; ++scene) {
    // The paper's five configurations in turn, then random (any order).
    Beacons b{};
    if (scene % 2 == 0) {
      b = kConfigurations[(scene / 2) % kConfigurations.size()].beacons;
    } else {
      for (Point2& p : b) p = {coord(rng), coord(rng)};
    }
    std::vector<Bearings> z(static_cast<std::size_t>(length(rng)));
    for (Bearings& zn : z) {
      zn = add_turns(exact_bearings(b, random_pose(rng, -150.0, 150.0)), rng);
      if (scene % 3 == 0) {
        for (double& v : zn) v += noise(rng);
      }
    }
    fixes += static_cast<int>(z.size());
    ok += expect_same_bits(b, z, {}, "scene " + std::to_string(scene));
    if (HasFailure()) return;
  }
  EXPECT_GT(fixes, 100000);
  EXPECT_GT(ok, fixes * 9 / 10);  // most fixes exist: the fast lanes are exercised
}

// Each case goes into every lane position among ordinary fixes.
TEST_P(Batch, EdgeCasesInEveryLaneGiveTheSingleFixesBitForBit) {
  for (const Configuration& config : {kConfigurations[0], kConfigurations[1]}) {
    const Beacons& b = config.beacons;
    const Pose ordinary{40.0, 45.0, 0.3};
    const Bearings good = exact_bearings(b, ordinary);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    const Circle k = circumcircle(b);
    const Pose on_circle{k.centre.x + k.radius * std::cos(1.0),
                         k.centre.y + k.radius * std::sin(1.0), 0.2};
    struct Case {
      std::string name;
      Bearings z;
    };
    std::vector<Case> cases = {
        {"NaN bearing", {good[0], nan, good[2]}},
        {"infinite bearing", {inf, good[1], good[2]}},
        {"bearing beyond the reduction range", {good[0] + 2.0 * kPi * 1e6, good[1], good[2]}},
        {"huge bearing", {good[0], good[1], 1e300}},
        {"heading beyond three turns",
         {good[0] + 8.0 * kPi, good[1] + 8.0 * kPi, good[2] + 8.0 * kPi}},
        {"heading near pi", exact_bearings(b, {ordinary.x, ordinary.y, kPi})},
        {"heading near -pi", exact_bearings(b, {ordinary.x, ordinary.y, -kPi + 1e-15})},
        {"on the circle", exact_bearings(b, on_circle)},
        {"on a beacon", exact_bearings(b, {b[2].x, b[2].y, 0.4})},
        {"next to a beacon", exact_bearings(b, {b[2].x + 1e-9, b[2].y, 0.4})},
        {"all bearings equal", {1.0, 1.0, 1.0}},
        {"zero bearings", {0.0, 0.0, 0.0}},
        {"negative zeros", {-0.0, -0.0, -0.0}},
    };
    // On the lines through two beacons, with the two bearings made equal
    // (lambda = 0: an infinite cotangent, and GGT's step-14 branch on the
    // line 1-2): beyond either beacon and between them (p = bi + t (bj - bi)).
    for (const int i : {0, 1, 2}) {
      const int j = (i + 1) % 3;
      for (const double t : {-3.0, -0.5, 0.25, 0.5, 1.5, 4.0}) {
        const Pose p{b[i].x + t * (b[j].x - b[i].x), b[i].y + t * (b[j].y - b[i].y), -1.0};
        Bearings z = exact_bearings(b, p);
        if (t < 0.0 || t > 1.0) {
          z[j] = z[i];
        } else {
          z[j] = z[i] + kPi;
        }
        cases.push_back({"on the line " + std::to_string(i + 1) + "-" + std::to_string(j + 1) +
                             " at t = " + std::to_string(t),
                         z});
      }
    }
    for (const Case& c : cases) {
      for (std::size_t lane = 0; lane < 8; ++lane) {
        std::vector<Bearings> z(9, good);
        z[lane] = c.z;
        expect_same_bits(
            b, z, {},
            std::string(config.name) + ": " + c.name + " in lane " + std::to_string(lane));
      }
    }
  }
}

TEST_P(Batch, CollinearAndCoincidentBeaconsGiveTheSingleFixesBitForBit) {
  std::mt19937_64 rng(7);
  std::vector<Bearings> z(40);
  for (const Configuration& c : kConfigurations) {
    for (Bearings& zn : z) zn = exact_bearings(c.beacons, random_pose(rng, 0.0, 100.0));
    // The robot on the line of collinear beacons, in some lanes.
    if (c.collinear) z[5] = exact_bearings(c.beacons, {30.0, 35.0, 0.1});
    expect_same_bits(c.beacons, z, {}, c.name);
  }
  const Beacons coincident = {{{1.0, 2.0}, {1.0, 2.0}, {5.0, 0.0}}};
  EXPECT_EQ(expect_same_bits(coincident, z, {}, "coincident beacons"), 0);
  const Beacons not_finite = {
      {{1.0, 2.0}, {std::numeric_limits<double>::infinity(), 2.0}, {5.0, 0.0}}};
  EXPECT_EQ(expect_same_bits(not_finite, z, {}, "an infinite beacon"), 0);
}

TEST_P(Batch, OptionsReachEveryLane) {
  const Beacons b = kConfigurations[1].beacons;
  std::mt19937_64 rng(3);
  std::vector<Bearings> z(64);
  for (Bearings& zn : z) zn = exact_bearings(b, random_pose(rng, 0.0, 100.0));
  FixOptions wide;
  wide.singular_tolerance = 0.3;  // a wide singular band: many lanes singular
  wide.beacon_tolerance = 0.2;
  const int ok = expect_same_bits(b, z, wide, "wide tolerances");
  EXPECT_LT(ok, 64);
  EXPECT_GT(ok, 0);
}

TEST_P(Batch, EveryLengthAroundTheVectorWidthIsSolved) {
  const Beacons b = kConfigurations[0].beacons;
  std::mt19937_64 rng(5);
  for (std::size_t length = 0; length <= 13; ++length) {
    std::vector<Bearings> z(length);
    for (Bearings& zn : z) zn = exact_bearings(b, random_pose(rng, 0.0, 100.0));
    expect_same_bits(b, z, {}, "length " + std::to_string(length));
  }
}

TEST_P(Batch, ARoomForTheFixesOfAnotherSizeIsRejected) {
  const Beacons b = kConfigurations[0].beacons;
  std::vector<Bearings> z(5, exact_bearings(b, {40.0, 45.0, 0.3}));
  for (const std::size_t room : {0, 4, 6}) {
    std::vector<Fix> fixes(room);
    try {
      GetParam().batch(b, z, fixes, {});
      ADD_FAILURE() << "room for " << room << " fixes was accepted for 5 bearing triples";
    } catch (const InvalidInput& e) {
      EXPECT_EQ(e.where(), "fixes");
      EXPECT_NE(std::string(e.what()).find("5 bearing triples"), std::string::npos) << e.what();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(BothSolvers, Batch, ::testing::ValuesIn(kBatches),
                         [](const ::testing::TestParamInfo<NamedBatch>& info) {
                           return std::string(info.param.name);
                         });

}  // namespace
}  // namespace setloc::planar::testing
