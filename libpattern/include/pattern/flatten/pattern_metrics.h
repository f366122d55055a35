// Measures of a flat pattern against lengths: the flat lengths, the paper's E_L (eq. 25) and
// the strain a pattern produces when it is worn on the 3D mesh.
#pragma once

#include <vector>

#include "pattern/mesh/triangle_mesh.h"

namespace pattern {

// #E lengths of the edges in the flat layout `flat` (#V, mm).
std::vector<double> flat_edge_lengths(const Topology& topo, const std::vector<Vec2>& flat);

// E_L = (1 / #E) sum_e |l0_e - l*_e| / l0_e, the paper's eq. 25, where l* are the flat lengths.
double length_error(const Topology& topo, const std::vector<Vec2>& flat, const std::vector<double>& rest_lengths);

// The least-squares energy the refinement minimises: sum_e ((l*_e - l0_e) / l0_e)^2.
double length_energy(const Topology& topo, const std::vector<Vec2>& flat, const std::vector<double>& rest_lengths);

// #E strains of each bar when the pattern is worn on the mesh: 3D length / flat length - 1.
std::vector<double> wear_strains(const TriangleMesh& mesh, const Topology& topo, const std::vector<Vec2>& flat);

struct StrainSummary {
  double min = 0.0, mean = 0.0, max = 0.0;
  double compressed_fraction = 0.0;  // fraction of bars in compression (the fabric is slack there)
};
// Over all edges; all zero for an empty list. A bar is in compression when its strain is below
// -compressed_below, so that round-off around 0 (an isometric layout) does not count.
StrainSummary summarize_strains(const std::vector<double>& strains, double compressed_below = 1e-9);

}  // namespace pattern
