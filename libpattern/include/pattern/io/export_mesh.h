// Mesh-like output files of a piece, all in mm, every number with 17 significant digits so a
// file reads back bit for bit:
//   mesh.obj        the 3D mesh that was solved
//   pattern.obj     the 2D pattern: the same vertices in the same order, the same faces, z = 0
//   pattern_uv.obj  the 3D mesh with the pattern as texture coordinates
//   edges.csv       v0,v1,length,rest_length,strain,kind per edge (0-based vertex ids)
//   strain.ply      the 3D mesh with per-vertex strain as colours, for any mesh viewer
//   pressure.ply    the 3D mesh with the pressure map (Pa and mmHg) as colours
// Each function returns the file's text; the caller writes it through the output folder.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pattern/garment.h"
#include "pattern/mesh/triangle_mesh.h"

namespace pattern {

std::string mesh_obj(const TriangleMesh& mesh, const std::string& comment = {});
// `flat` is #V; vertex v of the file is flat[v] with z = 0.
std::string pattern_obj(const TriangleMesh& mesh, const std::vector<Vec2>& flat, const std::string& comment = {});
// Texture coordinates (x - x0, y - y0) / S of the pattern's bounding box, with S its larger side
// in mm, so they lie in [0, 1]; S is written in a comment so mm can be recovered.
std::string pattern_uv_obj(const TriangleMesh& mesh, const std::vector<Vec2>& flat);

// `rest_lengths` and `strains` are #E; kind per edge from `kinds` (#E).
std::string edges_csv(const TriangleMesh& mesh, const Topology& topo, const std::vector<double>& rest_lengths,
                      const std::vector<double>& strains, const std::vector<EdgeKind>& kinds);

// Per-vertex strain = mean strain of the vertex's edges (#V), 0 for a vertex with no edge.
std::vector<double> vertex_strains(const TriangleMesh& mesh, const Topology& topo, const std::vector<double>& strains);

// ASCII PLY with x y z, red green blue (the strain colour ramp between `lo` and `hi`) and the
// strain itself as a double property.
std::string strain_ply(const TriangleMesh& mesh, const Topology& topo, const std::vector<double>& strains, double lo,
                       double hi);

// ASCII PLY with x y z, red green blue (the same colour ramp between `lo_pa` and `hi_pa`; grey
// where the pressure is undefined), and per vertex `pressure_pa`, `pressure_mmhg` (doubles) and
// `pressure_defined` (uchar 1 or 0; an undefined pressure is written as 0, never as nan).
std::string pressure_ply(const TriangleMesh& mesh, const std::vector<std::optional<double>>& pressures, double lo_pa,
                         double hi_pa);

// The colour ramp used by every strain picture: t in [0, 1] (clamped) to RGB in 0..255.
struct Rgb {
  int r = 0, g = 0, b = 0;
};
Rgb strain_colour(double t);

}  // namespace pattern
