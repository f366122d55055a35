#include "mesh/sewn_groups.h"

#include <algorithm>
#include <map>

#include "mesh/disjoint_sets.h"

namespace pattern {

std::vector<std::vector<VertexRef>> merged_sewn_groups(const std::vector<std::vector<VertexRef>>& groups) {
  std::map<VertexRef, int> group_of;
  DisjointSets sets(static_cast<int>(groups.size()));
  for (size_t g = 0; g < groups.size(); ++g)
    for (const VertexRef& ref : groups[g]) {
      const auto [it, fresh] = group_of.emplace(ref, static_cast<int>(g));
      if (!fresh) sets.unite(static_cast<int>(g), it->second);
    }
  std::map<int, std::vector<VertexRef>> merged;
  for (const auto& [ref, g] : group_of) merged[sets.find(g)].push_back(ref);
  std::vector<std::vector<VertexRef>> out;
  for (auto& [g, refs] : merged)
    if (refs.size() >= 2) out.push_back(std::move(refs));  // refs come sorted, once each, from the map
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace pattern
