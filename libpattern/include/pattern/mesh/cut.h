// Cutting a body into pieces: select a region (cut planes, a seed), draw seam curves on it
// (polylines of 3D points snapped to mesh edges by shortest paths), cut the mesh open along
// them, and name the connected parts. CGAL-free; the cut is a real split of vertices, so the
// two sides of every cut coincide vertex for vertex and sew_coincident_boundaries() sews them.
// Last, free openings the designer sews to elastic bands (a waistband, a cuff) are tagged sewn.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pattern/garment.h"
#include "pattern/mesh/triangle_mesh.h"

namespace pattern {

// ---- Primitives ---------------------------------------------------------------------------

// A mesh whose vertices were duplicated or renumbered, with where each vertex came from.
struct SplitMesh {
  TriangleMesh mesh;
  std::vector<int> source_vertex;  // #V of `mesh`: the vertex of the input it copies
};

// Duplicates vertices so that each listed edge {a, b} (vertex pairs, either order) gets a
// boundary on both sides: the faces around every vertex are grouped into fans that do not cross
// a cut edge (nor an edge with other than two faces), and each fan gets its own copy of the
// vertex. With no cut edges it only separates pinched (non-manifold) vertices. Face order is
// kept; new vertices are numbered by (input vertex, smallest face corner of the fan).
SplitMesh split_along_edges(const TriangleMesh& mesh, const std::vector<std::array<int, 2>>& cut_edges);

// The sub-mesh made of `faces` (indices into mesh.triangles, kept in that order), its vertices
// compacted in ascending input order.
SplitMesh extract_faces(const TriangleMesh& mesh, const std::vector<int>& faces);

// A cut plane: the region keeps the side the normal points to, (x - point) . normal >= 0.
struct CutPlane {
  Vec3 point = Vec3::Zero();   // mm
  Vec3 normal = Vec3::UnitZ();  // need not be unit length, must not be zero
};

// Clips `mesh` by the plane: triangles on the kept side stay, triangles across it are split
// exactly along the plane (one new vertex per crossed edge, shared by both faces), the rest go.
// Vertices closer to the plane than `snap` mm are moved onto it, so that no sliver is created.
// Unused vertices are dropped (order kept). The result may be empty.
TriangleMesh clip_by_plane(const TriangleMesh& mesh, const CutPlane& plane, double snap);

// Nearest point of triangle (a, b, c) to p.
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

// Shortest path along edges from vertex `from` to vertex `to` (Dijkstra over edge lengths,
// ties broken by vertex id so the path is deterministic). Returns the vertices from `from` to
// `to` inclusive, or an empty vector when they are not connected.
std::vector<int> shortest_edge_path(const TriangleMesh& mesh, const Topology& topo, int from, int to);

// ---- The cut ------------------------------------------------------------------------------

struct SeamCurve {
  std::string name;
  std::vector<Vec3> points;  // mm, on or near the surface, in order along the seam
  // A closed curve is a loop (the last point joins the first). An open one must run from a
  // boundary (or another seam) to a boundary (or another seam): it cuts the piece open.
  bool closed = false;
};

struct PieceSeed {
  std::string name;
  Vec3 point = Vec3::Zero();  // mm; the piece whose surface is nearest to it gets `name`
};

struct CutOptions {
  std::vector<CutPlane> planes;  // the region keeps the side all of them point to
  // Keep only the connected part of the region nearest to this point (mm); unset: keep all.
  std::optional<Vec3> seed;
  std::vector<SeamCurve> curves;
  std::vector<PieceSeed> names;
  // Largest distance (mm) of a curve point from the surface; beyond it the curve is "off the
  // surface" and the cut fails. Unset: twice the mean edge length of the region.
  std::optional<double> max_snap_distance;
  // How far (mm) an open curve's end may be moved to reach a boundary or another seam. Unset:
  // the same as max_snap_distance.
  std::optional<double> reach_distance;
  // Clipping moves vertices this fraction of the mean edge length onto a cut plane.
  double plane_snap_fraction = 0.05;
  std::string default_name = "piece";  // unnamed pieces are "<default_name>_<k>", k from 1
};

struct CurvePath {
  std::string name;
  std::vector<int> vertices;  // vertices of `CutResult::region` along the seam
  double length = 0.0;        // mm, along the mesh edges
  double max_snap_distance = 0.0;  // mm, largest distance of a given point from its vertex
  int cut_edges = 0;  // interior edges of the region it cut (edges on a boundary cannot be cut)
};

struct CutPiece {
  std::string name;
  TriangleMesh mesh;
  std::vector<int> region_vertex;  // #V: the vertex of `CutResult::region` it copies
  std::vector<int> region_face;    // #F: the face of the region it is
  int cut_boundary_edges = 0;      // boundary edges that a seam curve created
};

struct CutResult {
  TriangleMesh region;  // the selected region, before the seam cut (mm)
  std::vector<CurvePath> curves;
  std::vector<CutPiece> pieces;  // ordered by smallest region face
  int region_faces = 0;
  int dropped_components = 0;  // parts of the clipped region that the seed left out
  std::vector<std::string> warnings;
};

// Throws Error(bad_scene) naming the curve, point and distance when a curve point is off the
// surface, when an open curve does not reach a boundary or another seam, when two consecutive
// points are not connected on the surface, when the region is empty, when two names fall in one
// piece; Error(bad_mesh) when the input is not a manifold. `what` names the input in messages.
CutResult cut_into_pieces(const TriangleMesh& mesh, const CutOptions& options, std::string_view what = "mesh");

// ---- Bands --------------------------------------------------------------------------------

// A free opening sewn to an elastic band, named by a point on, near or in the middle of it.
struct BandRequest {
  std::string name;
  Vec3 point = Vec3::Zero();  // mm
};

struct BandRun {
  std::string name;
  std::vector<VertexRef> edges;  // (piece, edge of that piece), by piece then edge
  std::vector<int> pieces;       // the pieces the opening runs through, ascending
  double length = 0.0;           // mm, in 3D
  double distance = 0.0;         // mm, from the request's point to the nearest edge of the opening
};

// Tags every edge of the opening nearest each request's point EdgeKind::sewn, with edge_seam -1
// (sewn to no other piece): the solver then keeps those bars unstretched, as it does every sewn
// bar. An opening is a maximal set of free edges joined at vertices, where vertices in one of
// garment.sewn_nodes count as one; so run sew_coincident_boundaries() first, and an opening
// split by seams into several pieces (the neck of a front and a back) is taken whole.
// Throws Error(bad_scene) naming the band when no free edge is left or two bands name one
// opening. Requests are handled in order; the result is in that order.
std::vector<BandRun> sew_openings_to_bands(Garment& garment, const std::vector<BandRequest>& requests);

}  // namespace pattern
