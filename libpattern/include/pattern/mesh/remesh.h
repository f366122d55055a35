// Isotropic remeshing of a sewn assembly of pieces to near-regular triangles.
//
// The pieces are remeshed together, once: boundary vertices that coincide are welded into one
// assembly, every piece boundary (free openings and seams, including a piece's seam with itself)
// is a constrained polyline, and each piece is its own patch. The assembly is then split back
// along the constraints. So two pieces sewn together keep coincident seam vertices, exactly,
// and no boundary leaves its curve: constrained edges may be split (at their midpoints) or
// collapsed (onto one of their ends), but their vertices never move off the polyline.
// The CGAL work (Surface_mesh, isotropic_remeshing) lives in remesh.cpp only.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pattern/mesh/mesh_quality.h"
#include "pattern/mesh/triangle_mesh.h"

namespace pattern {

struct RemeshOptions {
  // Target edge length, mm. Unset: derived from the assembly's area so that it gets about
  // `target_faces` near-equilateral triangles.
  std::optional<double> target_edge_length;
  int target_faces = 6000;
  int iterations = 5;        // CGAL's split / collapse / flip / relax rounds
  int relaxation_steps = 3;  // tangential relaxation steps per round
  // Keep every vertex of the constrained polylines (boundaries, seams): constrained edges longer
  // than 4/3 of the target are split first, and none is collapsed. Gives worse triangles along
  // boundaries whose edges are much shorter than the target.
  bool protect_constraints = false;
  // Let constrained vertices slide along their polylines during relaxation (they stay on the
  // current polyline, which can be a chord of the original one). Off: they do not move at all.
  bool relax_constraints = false;
  // Boundary polyline vertices where it turns by more than this (degrees) are kept fixed, like
  // vertices where three or more constrained edges meet (seam ends and junctions).
  double corner_angle_deg = 45.0;
  // Boundary vertices of different pieces (or of one piece) closer than this, mm, are one
  // assembly vertex (0: bit-identical positions only, which is what a cut produces).
  double weld_tolerance = 0.0;
  QualityTarget target;
  // Return the input unchanged when every piece already meets `target` (and its mean edge length
  // is within 25% of target_edge_length, when that is given).
  bool skip_if_good = true;
};

struct RemeshResult {
  std::vector<TriangleMesh> meshes;  // one per input piece, same order
  std::vector<MeshQuality> before, after;  // per piece, against options.target
  bool skipped = false;
  std::string skip_reason;
  double target_edge_length = 0.0;  // mm, the length used (or that would have been used)
  int welded_vertices = 0;     // assembly vertices shared by two or more piece vertices
  int constrained_edges = 0;   // in the assembly after remeshing
  int fixed_vertices = 0;      // corners and junctions kept in place
  int forced_collapses = 0;    // short edges CGAL left and remesh_assembly collapsed itself
  int flips = 0;               // Delaunay flips of obtuse triangles CGAL left
  bool meets_target = false;   // every piece's `after` meets the target
  std::vector<std::string> warnings;  // e.g. a piece whose topology changed
};

// Remeshes `pieces` (mm, each an edge-manifold oriented mesh) as one sewn assembly. Throws
// Error(bad_mesh) naming the piece when a mesh is not a manifold or welding its boundary
// vertices makes the assembly non-manifold, Error(bad_usage) for a non-positive target.
// `names` (optional, same size) name the pieces in messages.
RemeshResult remesh_assembly(const std::vector<TriangleMesh>& pieces, const RemeshOptions& options,
                             const std::vector<std::string>& names = {});

}  // namespace pattern
