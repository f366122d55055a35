// Union-find over 0..n-1 (path halving; the smaller index is the root), for every grouping in
// src/mesh: coincident or sewn vertices, face components, the fans around a vertex.
#pragma once

#include <cstddef>
#include <numeric>
#include <vector>

namespace pattern {

class DisjointSets {
 public:
  explicit DisjointSets(int n = 0) { reset(n); }

  // Every element alone again, reusing the storage (for a union-find per vertex ring).
  void reset(int n) {
    parent_.resize(static_cast<std::size_t>(n));
    std::iota(parent_.begin(), parent_.end(), 0);
  }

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
