// Connected components of a subpaving: boxes connect when their tree CELLS touch (exact lattice
// test, corners included). Every box lies in its cell, so groups of cells that do not touch are
// disjoint closed sets covering inner ∪ boundary: a connected part of X lies in one component
// whatever contraction did to the boxes. Dual recursion over the cells' tree with union-find, no
// pairwise test (docs/sivia.md).
#pragma once

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include "setloc/error.hpp"
#include "sivia/box.hpp"
#include "sivia/cell.hpp"
#include "sivia/lattice.hpp"
#include "sivia/memory.hpp"
#include "sivia/paving.hpp"

namespace setloc::sivia {

// A component names its boxes by index into the paving (Paving::box) rather than copying them:
// a million 64-byte copies cost more than finding the components (docs/sivia.md).
template <int N>
struct Component {
  std::vector<std::uint32_t> members;  // Paving::box indices, canonical order (keep_members)
  Box<N> hull = Box<N>::empty();
  double volume = 0.0;          // sum of the boxes' volumes (round to nearest)
  std::size_t count = 0;        // boxes in the component
  std::size_t inner_count = 0;  // inner boxes: > 0 proves the component meets X
};

namespace detail {

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) {
    reserve_on_huge_pages(&parent_, n);
    parent_.resize(n);
    std::iota(parent_.begin(), parent_.end(), std::uint32_t{0});
  }
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  // The smaller root wins: the final roots do not depend on the order of the unions' sides.
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a < b) {
      parent_[b] = a;
    } else if (b < a) {
      parent_[a] = b;
    }
  }

 private:
  std::vector<std::uint32_t> parent_;
};

// Components of cells in canonical order; labels[i] is the component of cells[i], numbered by
// first appearance. run() returns -1, labels untouched, if the cells are not in canonical order.
template <int N>
class CellLabeller {
 public:
  CellLabeller(const Lattice<N>& lattice, const std::vector<Cell<N>>& cells)
      : lattice_(lattice), cells_(cells), uf_(cells.size()) {}

  int run(std::vector<int>* labels) {
    if (!build()) return -1;
    if (root_ >= 0) settle(root_);
    // Union-find keeps the smallest index as the root, so a component's root is its first
    // cell: labelled before any other cell of it.
    const std::size_t n = cells_.size();
    reserve_on_huge_pages(labels, n);
    labels->assign(n, -1);
    int count = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t r = uf_.find(static_cast<std::uint32_t>(i));
      (*labels)[i] = r == i ? count++ : (*labels)[r];
    }
    return count;
  }

 private:
  using Ref = std::int32_t;  // >= 0: a node; < 0: leaf ~ref
  // A branching node of the tree: its cell is the ancestor of its cells at `level`.
  struct Node {
    Ref child[2];
    std::uint32_t rep;  // a cell of the subtree
    std::int16_t level;
    bool unified;  // every cell of the subtree in one union-find set
  };

  // The tree of the kept cells: one branching node per pair of neighbours in canonical order,
  // at the level where their paths part (a Cartesian tree of those levels). A cell inside the
  // previous kept one (a duplicate, or overlaid pavings) joins it instead.
  bool build() {
    reserve_on_huge_pages(&leaves_, cells_.size());
    reserve_on_huge_pages(&nodes_, cells_.size());
    std::vector<Ref> spine;  // the right spine, levels increasing upwards
    for (std::size_t i = 0; i < cells_.size(); ++i) {
      const auto ci = static_cast<std::uint32_t>(i);
      if (leaves_.empty()) {
        leaves_.push_back(ci);
        continue;
      }
      const Cell<N>& prev = cells_[leaves_.back()];
      const int t = lattice_.common_level(prev, cells_[i]);
      if (t == prev.level()) {
        uf_.unite(leaves_.back(), ci);
        continue;
      }
      if (t == cells_[i].level() || lattice_.path_bit(prev, t) != 0) return false;
      const Ref left_leaf = ~static_cast<Ref>(leaves_.size() - 1);
      leaves_.push_back(ci);
      const Ref id = static_cast<Ref>(nodes_.size());
      nodes_.push_back({{left_leaf, ~static_cast<Ref>(leaves_.size() - 1)},
                        ci,
                        static_cast<std::int16_t>(t),
                        false});
      Ref last = -1;
      while (!spine.empty() && nodes_[spine.back()].level > t) {
        last = spine.back();
        spine.pop_back();
      }
      if (last >= 0) nodes_[id].child[0] = last;
      if (!spine.empty()) nodes_[spine.back()].child[1] = id;
      spine.push_back(id);
    }
    if (!spine.empty()) root_ = spine.front();
    return true;
  }

  // Links the two subtrees of every node, children before parents.
  void settle(Ref r) {
    Node& nd = nodes_[r];
    for (Ref c : nd.child)
      if (c >= 0) settle(c);
    link(nd.child[0], nd.child[1]);
    nd.unified = unified(nd.child[0]) && unified(nd.child[1]) &&
                 uf_.find(rep(nd.child[0])) == uf_.find(rep(nd.child[1]));
  }

  Cell<N> cell(Ref r) const {
    return r >= 0 ? lattice_.ancestor(cells_[nodes_[r].rep], nodes_[r].level) : cells_[leaves_[~r]];
  }
  int level(Ref r) const { return r >= 0 ? nodes_[r].level : cells_[leaves_[~r]].level(); }
  std::uint32_t rep(Ref r) const { return r >= 0 ? nodes_[r].rep : leaves_[~r]; }
  bool unified(Ref r) const { return r < 0 || nodes_[r].unified; }

  // Whether some cell of subtree a touches some cell of subtree b.
  bool any_contact(Ref a, Ref b) const {
    if (!touch(cell(a), cell(b))) return false;
    if (a < 0 && b < 0) return true;
    if (b >= 0 && (a < 0 || level(b) < level(a))) std::swap(a, b);
    return any_contact(nodes_[a].child[0], b) || any_contact(nodes_[a].child[1], b);
  }

  // Unites every pair of touching cells of subtrees a and b (up to what union-find knows).
  void link(Ref a, Ref b) {
    if (!touch(cell(a), cell(b))) return;
    if (unified(a) && unified(b)) {
      if (uf_.find(rep(a)) != uf_.find(rep(b)) && any_contact(a, b)) uf_.unite(rep(a), rep(b));
      return;
    }
    if (unified(a) || (!unified(b) && level(b) < level(a))) std::swap(a, b);
    link(nodes_[a].child[0], b);
    link(nodes_[a].child[1], b);
  }

  const Lattice<N>& lattice_;
  const std::vector<Cell<N>>& cells_;
  UnionFind uf_;
  std::vector<std::uint32_t> leaves_;
  std::vector<Node> nodes_;
  Ref root_ = -1;
};

template <int N>
void check_cells(const Lattice<N>& lattice, const std::vector<Cell<N>>& cells) {
  for (const Cell<N>& c : cells)
    if (!lattice.on_schedule(c))
      throw InvalidInput("sivia::connected_components", "a cell that is not a node of the lattice");
}

}  // namespace detail

// Labels cells (any order) by connected component of the closed cells: labels[i] is the
// component of cells[i], components numbered in canonical order of their first cell. Returns the
// number of components. The cells must be nodes of the lattice (as the paver's are).
template <int N>
int label_components(const Lattice<N>& lattice, const std::vector<Cell<N>>& cells,
                     std::vector<int>* labels) {
  detail::check_cells(lattice, cells);
  if (const int count = detail::CellLabeller<N>(lattice, cells).run(labels); count >= 0)
    return count;
  const std::size_t n = cells.size();
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), std::uint32_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return lattice.less(cells[a], cells[b]);
  });
  std::vector<Cell<N>> sorted(n);
  for (std::size_t i = 0; i < n; ++i) sorted[i] = cells[order[i]];
  std::vector<int> sorted_labels;
  const int count = detail::CellLabeller<N>(lattice, sorted).run(&sorted_labels);
  labels->assign(n, -1);
  for (std::size_t i = 0; i < n; ++i) (*labels)[order[i]] = sorted_labels[i];
  return count;
}

// Copies of a component's boxes, in canonical order.
template <int N>
std::vector<PavingBox<N>> boxes_of(const Paving<N>& paving, const Component<N>& c) {
  std::vector<PavingBox<N>> out;
  out.reserve(c.members.size());
  for (std::uint32_t k : c.members) out.push_back(paving.box(k));
  return out;
}

struct ComponentOptions {
  bool keep_members = true;  // list each component's boxes (else only hull, volume and counts)
};

// The connected components of inner ∪ boundary, in canonical order (by their first box). Clears
// out, fills it, returns the count.
template <int N>
int connected_components(const Paving<N>& paving, std::vector<Component<N>>* out,
                         const ComponentOptions& options = {}) {
  out->clear();
  const Lattice<N>& lattice = paving.lattice;
  const std::size_t ni = paving.inner.size();
  const std::size_t nb = paving.boundary.size();
  if (ni + nb > std::size_t{0xffffffff})
    throw InvalidInput("sivia::connected_components", "more than 2^32 - 1 boxes");
  // Merge the two canonical lists: order[k] is the Paving::box index of the k-th cell.
  std::vector<Cell<N>> cells;
  std::vector<std::uint32_t> order;
  reserve_on_huge_pages(&cells, ni + nb);
  reserve_on_huge_pages(&order, ni + nb);
  for (std::size_t i = 0, j = 0; i < ni || j < nb;) {
    const bool take_inner =
        j >= nb || (i < ni && lattice.less(paving.inner[i].cell, paving.boundary[j].cell));
    order.push_back(static_cast<std::uint32_t>(take_inner ? i : ni + j));
    cells.push_back(take_inner ? paving.inner[i++].cell : paving.boundary[j++].cell);
  }
  std::vector<int> labels;
  const int count = label_components(lattice, cells, &labels);
  std::vector<Cell<N>>().swap(cells);
  out->resize(static_cast<std::size_t>(count));
  if (options.keep_members) {
    std::vector<std::size_t> sizes(static_cast<std::size_t>(count), 0);
    for (int l : labels) ++sizes[static_cast<std::size_t>(l)];
    for (int c = 0; c < count; ++c) reserve_on_huge_pages(&(*out)[c].members, sizes[c]);
  }
  for (std::size_t k = 0; k < labels.size(); ++k) {
    Component<N>& comp = (*out)[static_cast<std::size_t>(labels[k])];
    const std::uint32_t index = order[k];
    const PavingBox<N>& b = paving.box(index);
    if (options.keep_members) comp.members.push_back(index);
    comp.hull = hull(comp.hull, b.box);
    comp.volume += b.box.volume();
    ++comp.count;
    if (paving.is_inner(index)) ++comp.inner_count;
  }
  return count;
}

}  // namespace setloc::sivia
