#include "sivia/components.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "sivia/lattice.hpp"
#include "sivia_testing.hpp"

namespace setloc::sivia {
namespace {

// Leaves of a random subtree of the lattice's tree, each kept with probability `keep`.
template <int N>
void random_leaves(const Lattice<N>& lat, const Cell<N>& c, std::mt19937_64& rng, int max_level,
                   double keep, std::vector<Cell<N>>* out) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int k = lat.split_dim(c.level());
  const double stop = c.level() < 3 ? 0.0 : 0.25;
  if (k < 0 || c.level() >= max_level || u(rng) < stop) {
    if (u(rng) < keep) out->push_back(c);
    return;
  }
  random_leaves(lat, c.child(k, 0), rng, max_level, keep, out);
  random_leaves(lat, c.child(k, 1), rng, max_level, keep, out);
}

// Labels by pairwise touching and union-find, renumbered by first appearance.
template <int N>
std::vector<int> brute_force_labels(const std::vector<Cell<N>>& cells) {
  detail::UnionFind uf(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i)
    for (std::size_t j = i + 1; j < cells.size(); ++j)
      if (touch(cells[i], cells[j]))
        uf.unite(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
  std::vector<int> labels(cells.size());
  std::vector<int> of_root(cells.size(), -1);
  int next = 0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const auto r = uf.find(static_cast<std::uint32_t>(i));
    if (of_root[r] < 0) of_root[r] = next++;
    labels[i] = of_root[r];
  }
  return labels;
}

std::vector<int> renumber(const std::vector<int>& labels) {
  std::vector<int> out(labels.size());
  std::vector<int> map(labels.size() + 1, -1);
  int next = 0;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (map[labels[i]] < 0) map[labels[i]] = next++;
    out[i] = map[labels[i]];
  }
  return out;
}

template <int N>
Paving<N> paving_of(const Lattice<N>& lat, const std::vector<Cell<N>>& cells) {
  Paving<N> p;
  p.lattice = lat;
  for (const Cell<N>& c : cells) p.boundary.push_back({lat.box(c), c});
  return p;
}

TEST(Components, CellsTouchingAtACornerOnlyAreOneComponent) {
  const Lattice<2> lat2(Box<2>::filled(Interval(0.0, 2.0)));
  const Cell<2> r2 = Cell<2>::root();
  std::vector<Component<2>> comps2;
  const Paving<2> corner2 =
      paving_of(lat2, {r2.child(0, 0).child(1, 0), r2.child(0, 1).child(1, 1)});
  EXPECT_EQ(connected_components(corner2, &comps2), 1);
  EXPECT_EQ(comps2[0].count, 2u);
  EXPECT_EQ(comps2[0].hull, lat2.initial());

  const Lattice<3> lat3(Box<3>::filled(Interval(0.0, 2.0)));
  const Cell<3> r3 = Cell<3>::root();
  const Cell<3> low = r3.child(0, 0).child(1, 0).child(2, 0);
  const Cell<3> high = r3.child(0, 1).child(1, 1).child(2, 1);
  std::vector<Component<3>> comps3;
  EXPECT_EQ(connected_components(paving_of(lat3, {low, high}), &comps3), 1);
  // Move one corner piece a step away: two components.
  const Cell<3> high_far = high.child(0, 1).child(1, 1).child(2, 1);
  EXPECT_EQ(connected_components(paving_of(lat3, {low, high_far}), &comps3), 2);
}

TEST(Components, CellsOfDifferentSizesTouchingAlongAnEdgeAreOneComponent) {
  const Lattice<3> lat(Box<3>::filled(Interval(0.0, 1.0)));
  const Cell<3> r = Cell<3>::root();
  // The big cell [0, 1/2]^3 and a small one meeting it along the edge x = y = 1/2.
  const Cell<3> big = r.child(0, 0).child(1, 0).child(2, 0);
  Cell<3> small = r.child(0, 1).child(1, 1).child(2, 0);
  small = small.child(0, 0).child(1, 0).child(2, 1).child(0, 0).child(1, 0).child(2, 0);
  std::vector<Component<3>> comps;
  EXPECT_EQ(connected_components(paving_of(lat, {big, small}), &comps), 1);
}

TEST(Components, LabelsAgreeWithPairwiseTouchingOnRandomSubpavings) {
  std::mt19937_64 rng(testing::seed_from_test_name());
  const Lattice<3> lat(Box<3>({Interval(0.0, 3.0), Interval(-1.0, 1.0), Interval(5.0, 6.0)}));
  int total_components = 0;
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<Cell<3>> cells;
    random_leaves(lat, Cell<3>::root(), rng, 14, trial % 2 ? 0.35 : 0.7, &cells);
    std::shuffle(cells.begin(), cells.end(), rng);
    std::vector<int> labels;
    const int count = label_components(lat, cells, &labels);
    const std::vector<int> expected = brute_force_labels(cells);
    EXPECT_EQ(renumber(labels), expected) << "trial " << trial << ", " << cells.size() << " cells";
    EXPECT_EQ(count,
              expected.empty() ? 0 : *std::max_element(expected.begin(), expected.end()) + 1);
    total_components += count;
  }
  EXPECT_GT(total_components, 100);  // the trials are not all one blob
}

TEST(Components, LabelsAgreeWithPairwiseTouchingInTwoDimensions) {
  std::mt19937_64 rng(testing::seed_from_test_name());
  const Lattice<2> lat(Box<2>({Interval(0.0, 1.0), Interval(0.0, 4.0)}), 0.45);
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<Cell<2>> cells;
    random_leaves(lat, Cell<2>::root(), rng, 12, 0.5, &cells);
    std::vector<int> labels;
    label_components(lat, cells, &labels);
    EXPECT_EQ(renumber(labels), brute_force_labels(cells)) << "trial " << trial;
  }
}

TEST(Components, DuplicateAndNestedCellsJoinTheCellHoldingThem) {
  const Lattice<2> lat(Box<2>::filled(Interval(0.0, 1.0)));
  const Cell<2> r = Cell<2>::root();
  const Cell<2> a = r.child(0, 0).child(1, 0);                            // [0, 1/2]²
  const Cell<2> inside = a.child(0, 1).child(1, 1);                       // [1/4, 1/2]²
  const Cell<2> far = r.child(0, 1).child(1, 1).child(0, 1).child(1, 1);  // [3/4, 1]²
  std::vector<int> labels;
  EXPECT_EQ(label_components(lat, {far, inside, a, a, far}, &labels), 2);
  EXPECT_EQ(labels, (std::vector<int>{1, 0, 0, 0, 1}));
}

TEST(Components, AreNumberedInCanonicalOrderWithTheirBoxesSorted) {
  std::mt19937_64 rng(testing::seed_from_test_name());
  const Lattice<3> lat(Box<3>::filled(Interval(-1.0, 1.0)));
  std::vector<Cell<3>> cells;
  random_leaves(lat, Cell<3>::root(), rng, 12, 0.3, &cells);
  const Paving<3> p = paving_of(lat, cells);  // random_leaves visits depth first: sorted
  std::vector<Component<3>> comps;
  const int count = connected_components(p, &comps);
  ASSERT_GT(count, 3);
  std::size_t boxes = 0;
  for (int c = 0; c < count; ++c) {
    const auto bs = boxes_of(p, comps[c]);
    boxes += bs.size();
    for (std::size_t i = 1; i < bs.size(); ++i)
      EXPECT_LT(lat.key(bs[i - 1].cell), lat.key(bs[i].cell));
    if (c > 0) {
      EXPECT_LT(lat.key(p.box(comps[c - 1].members[0]).cell), lat.key(bs[0].cell));
    }
    Box<3> h = Box<3>::empty();
    for (const auto& b : bs) h = hull(h, b.box);
    EXPECT_EQ(h, comps[c].hull);
  }
  EXPECT_EQ(boxes, cells.size());
  // The members name every box of the paving exactly once.
  std::vector<int> seen(p.size(), 0);
  for (const auto& c : comps)
    for (std::uint32_t k : c.members) ++seen.at(k);
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), static_cast<long>(p.size()));
}

TEST(Components, CellsThatAreNotNodesOfTheLatticeAreRejected) {
  const Lattice<2> lat(Box<2>({Interval(0.0, 4.0), Interval(0.0, 1.0)}));
  const Cell<2> off = Cell<2>::root().child(1, 0);  // the tree cuts x first
  std::vector<int> labels;
  EXPECT_THROW(label_components(lat, {off}, &labels), InvalidInput);
}

}  // namespace
}  // namespace setloc::sivia
