// Reading back an earlier run's `edges.csv` (export_mesh.h): its strains, for a solve that
// starts from them (solve.relax's `start_from`, RelaxStart::piece_strains).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "pattern/mesh/triangle_mesh.h"

namespace pattern {

struct EdgesCsvStrains {
  // One per edge of the piece, in its edge order; empty where the file's edges are not the
  // piece's.
  std::vector<double> strains;
  // Why they are not, for a warning: the edge counts, or the first edge whose vertices or 3D
  // length differ (the mesh changed: another remesh target, another cut, another file).
  std::string mismatch;
};

// The strains of `file` (v0,v1,length,rest_length,strain,kind per edge) where its edges are
// those of `mesh` and `topo`: the same vertex pairs in the same order, and 3D lengths equal to
// 1e-9 of the edge. Throws Error(io_failed) where the file cannot be read, and Error(bad_scene)
// naming the file and line where it is not an edges.csv (header, column count, a number that
// does not parse or is not finite).
EdgesCsvStrains read_edges_csv_strains(const std::filesystem::path& file, const TriangleMesh& mesh,
                                       const Topology& topo);

}  // namespace pattern
