// Union-find over 0..n-1, for grouping coincident or sewn vertices (sew.cpp, split_piece.cpp).
#pragma once

#include <cstddef>
#include <numeric>
#include <vector>

namespace pattern {

class DisjointSets {
 public:
  explicit DisjointSets(int n) : parent_(static_cast<std::size_t>(n)) { std::iota(parent_.begin(), parent_.end(), 0); }

  int find(int i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }

  // The smaller root stays the root, so a group's representative does not depend on the order
  // of the unions: outputs keyed by it come out the same whatever order the pairs arrive in.
  void unite(int a, int b) {
    const int ra = find(a), rb = find(b);
    if (ra < rb) parent_[rb] = ra;
    else if (rb < ra) parent_[ra] = rb;
  }

 private:
  std::vector<int> parent_;
};

}  // namespace pattern
