#include "pattern/flatten/pattern_metrics.h"

#include <algorithm>
#include <cmath>

#include "pattern/mesh/geometry.h"

namespace pattern {

std::vector<double> flat_edge_lengths(const Topology& topo, const std::vector<Vec2>& flat) {
  std::vector<double> lengths(topo.edges.size());
  for (size_t e = 0; e < topo.edges.size(); ++e) lengths[e] = (flat[topo.edges[e][0]] - flat[topo.edges[e][1]]).norm();
  return lengths;
}

double length_error(const Topology& topo, const std::vector<Vec2>& flat, const std::vector<double>& rest_lengths) {
  if (topo.edges.empty()) return 0.0;
  double sum = 0.0;
  for (size_t e = 0; e < topo.edges.size(); ++e) {
    const double l = (flat[topo.edges[e][0]] - flat[topo.edges[e][1]]).norm();
    sum += std::abs(rest_lengths[e] - l) / rest_lengths[e];
  }
  return sum / static_cast<double>(topo.edges.size());
}

double length_energy(const Topology& topo, const std::vector<Vec2>& flat, const std::vector<double>& rest_lengths) {
  double sum = 0.0;
  for (size_t e = 0; e < topo.edges.size(); ++e) {
    const double l = (flat[topo.edges[e][0]] - flat[topo.edges[e][1]]).norm();
    const double r = (l - rest_lengths[e]) / rest_lengths[e];
    sum += r * r;
  }
  return sum;
}

std::vector<double> wear_strains(const TriangleMesh& mesh, const Topology& topo, const std::vector<Vec2>& flat) {
  const auto lengths3d = edge_lengths(mesh, topo);
  std::vector<double> strains(topo.edges.size());
  for (size_t e = 0; e < topo.edges.size(); ++e) {
    const double l = (flat[topo.edges[e][0]] - flat[topo.edges[e][1]]).norm();
    strains[e] = l > 0 ? lengths3d[e] / l - 1.0 : 0.0;
  }
  return strains;
}

StrainSummary summarize_strains(const std::vector<double>& strains, double compressed_below) {
  StrainSummary s;
  if (strains.empty()) return s;
  s.min = *std::min_element(strains.begin(), strains.end());
  s.max = *std::max_element(strains.begin(), strains.end());
  double sum = 0.0;
  size_t compressed = 0;
  for (double v : strains) {
    sum += v;
    if (v < -compressed_below) ++compressed;
  }
  s.mean = sum / static_cast<double>(strains.size());
  s.compressed_fraction = static_cast<double>(compressed) / static_cast<double>(strains.size());
  return s;
}

}  // namespace pattern
