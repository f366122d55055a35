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
// 1e-9 of the edge, and not the 3D lengths of a run that skipped the solver. A file with more
// edges than the piece gives them where it has every edge of the piece under the same vertex
// pair, with its length: the file of the piece joined with a split's small part
// (merge_pieces.h keeps the piece's vertex numbers). Throws
// Error(io_failed) where the file does not exist or cannot be read, and Error(bad_scene) where
// it is a folder, or (naming the file and line) not an edges.csv: the header, the column
// count, a vertex number, or a length, rest length or strain that does not parse or is not
// finite. The `kind` column is not read.
EdgesCsvStrains read_edges_csv_strains(const std::filesystem::path& file, const TriangleMesh& mesh,
                                       const Topology& topo);

}  // namespace pattern
