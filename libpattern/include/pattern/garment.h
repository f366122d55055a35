// The data model: a garment is one or more pieces, each a triangle mesh of fabric as worn,
// with its boundary edges classified, its anchors, and, once solved, its relaxed lengths and
// flat pattern.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pattern/mesh/triangle_mesh.h"

namespace pattern {

enum class EdgeKind {
  interior,  // has a face on both sides
  free,      // an opening left unsewn: a cuff, a hem
  sewn,      // sewn to a seam: to another piece, or to another part of this piece's boundary
};
std::string_view to_string(EdgeKind kind);

enum class AnchorTarget { pressure, strain };

struct Anchor {
  AnchorTarget target = AnchorTarget::pressure;
  double value = 0.0;  // Pa for pressure, dimensionless for strain
  Vec3 point = Vec3::Zero();  // as given in the scene, in mm
  int vertex = -1;            // the nearest vertex of the piece
  double snap_distance = 0.0; // |point - position(vertex)|, mm
};

enum class PressureModel {
  membrane,  // p = normal component of the net bar force / vertex area (Laplace's law)
  paper,     // the paper's eq. 5, p = s / (2 pi kappa_H) sum (-t.n) theta eps
};
std::string_view to_string(PressureModel model);

struct Material {
  PressureModel pressure_model = PressureModel::membrane;
  double stiffness = 10.04;  // membrane stiffness, N/m (= N/mm * 1000); used by `membrane`
  double s = 242.56;         // the paper's material coefficient; used by `paper`
  // The fabric's coefficient of friction on the skin (Coulomb's). Default mode under the
  // membrane model lets each vertex's tangential traction reach friction x pressure instead of
  // asking it to vanish (friction_cone.h); 0: the frictionless balance, the paper's.
  double friction = 0.0;
};

// A layout of a piece computed by a baseline method (LSCM, ARAP, shrink), kept for comparison.
struct BaselineLayout {
  std::string name;                  // "lscm", "arap", "shrink"
  std::vector<Vec2> flat_positions;  // #V, mm
  double seconds = 0.0;
};

struct Piece {
  std::string name;
  std::string source;  // the file (and group) it was read from, for messages
  TriangleMesh mesh;   // mm
  Topology topology;   // always built from `mesh`; rebuild after changing the mesh

  std::vector<EdgeKind> edge_kind;  // #E
  std::vector<int> edge_seam;       // #E, index into Garment::seams, or -1
  std::vector<Anchor> anchors;

  // Results. Empty until the stage that provides them has run.
  std::vector<double> rest_lengths;  // #E, relaxed (cut) lengths l0, mm
  std::vector<double> strains;       // #E, eps = l / l0 - 1
  std::vector<Vec2> flat_positions;  // #V, the pattern in the plane, mm
  std::vector<BaselineLayout> baselines;  // in the order the baseline stages ran

  // Sets edge_kind from the topology alone: boundary edges free, the rest interior;
  // clears seams. Call after the mesh or topology changed.
  void reset_edge_kinds();

  // Replaces the mesh: builds its topology (throwing Error(bad_mesh) named by `what`, or by
  // the piece's name), resets the edge kinds, and clears every result computed on the old mesh.
  void set_mesh(TriangleMesh new_mesh, const std::string& what = {});
};

// A piece with `mesh`, its topology built and every boundary edge free.
Piece make_piece(std::string name, TriangleMesh mesh, std::string source = {});

// A vertex of one piece.
struct VertexRef {
  int piece = -1;
  int vertex = -1;
  friend bool operator==(const VertexRef&, const VertexRef&) = default;
  friend auto operator<=>(const VertexRef&, const VertexRef&) = default;
};

// Two runs of boundary edges sewn to each other. A self-seam has side_a.piece == side_b.piece.
struct Seam {
  struct Side {
    int piece = -1;
    std::vector<int> edges;     // boundary edges of that piece, in order along the seam
    std::vector<int> vertices;  // their vertices in order, edges.size() + 1 of them (or equal for a closed seam)
  };
  std::string name;
  Side side_a, side_b;  // side_a.vertices[i] is sewn to side_b.vertices[i]
};

// A part of the garment where the mean pressure is prescribed, over an area rather than at a
// point: a band between two heights along the body's up (a calf band asked 20 mmHg), or a ball
// around a point (a scar under a burn garment). Geometric, so that it survives the pieces being
// cut, split or joined; the vertices it holds are those the pressure map counts (solve/
// pressure_regions.h), over every piece.
enum class RegionShape { band, ball };

struct PressureRegion {
  std::string name;
  double value = 0.0;  // Pa, the area-weighted mean pressure asked over the region
  RegionShape shape = RegionShape::band;
  Vec3 up = Vec3::UnitZ();   // band: unit up on the body (the scene's)
  double from = 0.0, to = 0.0;  // band: heights p . up in [from, to), mm
  Vec3 center = Vec3::Zero();   // ball, mm
  double radius = 0.0;          // ball, mm
  // Weight of the rows asking every vertex the region holds for `value`, each weighted by the
  // square root of its share of the region's area, relative to the mean's own row: 0 asks the
  // mean only and leaves its spread to the smoothing rows.
  double evenness = 0.0;

  bool contains(const Vec3& position) const;
};

struct Garment {
  std::vector<Piece> pieces;
  std::vector<Seam> seams;
  // Groups of vertices sewn into one node (eq. 6 of the paper): every group has >= 2 members,
  // sorted, and the groups are sorted by their first member.
  std::vector<std::vector<VertexRef>> sewn_nodes;
  Material material;
  std::vector<PressureRegion> pressure_regions;

  int piece_index(std::string_view name) const;  // -1 if absent
};

}  // namespace pattern
