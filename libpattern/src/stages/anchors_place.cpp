#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>

#include "pattern/error.h"
#include "pattern/format.h"
#include "pattern/mesh/geometry.h"
#include "pattern/solve/pressure_regions.h"
#include "stages/stages.h"

namespace pattern::stages {
namespace {

// A seam through the vertex (the first of its edges' seams), or nullptr: the figures name it,
// because the pressure asked there is the sewn node's, spread over every piece sewn there.
const Seam* seam_at(const Garment& garment, const Piece& piece, int vertex) {
  if (piece.edge_seam.size() != piece.topology.edges.size()) return nullptr;
  const auto& edges = piece.topology.vertex_edges;
  for (const int* e = edges.begin(vertex); e != edges.end(vertex); ++e)
    if (piece.edge_seam[*e] >= 0) return &garment.seams[piece.edge_seam[*e]];
  return nullptr;
}

class AnchorsPlaceStage final : public Stage {
 public:
  AnchorsPlaceStage() {
    info_.name = "anchors.place";
    info_.summary = "snap each anchor of the scene to the nearest vertex of its piece; check each pressure region holds vertices";
    info_.section = "anchoring";
    info_.options = {
        {.name = "max_distance",
         .type = OptionType::number,
         .min = 0.0,
         .unit = "mm",
         .help = "an anchor farther than this from every vertex is an error; default: 3 mean edge lengths of the piece"},
    };
    info_.needs = {std::string(facts::valid_mesh)};
    info_.provides = {std::string(facts::anchors)};
  }
  const StageInfo& info() const override { return info_; }

  // Always planned, so that solve.relax can need its fact; with no anchors and no pressure
  // regions it skips at run time.
  void run(StageContext& ctx) const override {
    Garment& garment = ctx.garment;
    garment.pressure_regions.clear();
    if (ctx.scene.anchors.empty() && ctx.scene.pressure_regions.empty()) {
      for (auto& piece : garment.pieces) piece.anchors.clear();
      ctx.skip("the scene has no anchors and no pressure regions: no pressure or strain rows");
      return;
    }
    place_regions(ctx);
    std::vector<double> mean_edge(garment.pieces.size(), 0.0);
    for (size_t p = 0; p < garment.pieces.size(); ++p) {
      garment.pieces[p].anchors.clear();
      const auto lengths = edge_lengths(garment.pieces[p].mesh, garment.pieces[p].topology);
      for (double l : lengths) mean_edge[p] += l / static_cast<double>(lengths.size());
    }
    nlohmann::json placed = nlohmann::json::array();
    for (size_t i = 0; i < ctx.scene.anchors.size(); ++i) {
      const AnchorSpec& spec = ctx.scene.anchors[i];
      const std::string where = "anchors[" + std::to_string(i) + "]";
      int best_piece = -1, best_vertex = -1;
      double best = INFINITY;
      for (size_t p = 0; p < garment.pieces.size(); ++p) {
        if (spec.piece && garment.pieces[p].name != *spec.piece) continue;
        const auto& positions = garment.pieces[p].mesh.positions;
        for (size_t v = 0; v < positions.size(); ++v) {
          const double d = (positions[v] - spec.point).squaredNorm();
          if (d < best) {
            best = d;
            best_piece = static_cast<int>(p);
            best_vertex = static_cast<int>(v);
          }
        }
      }
      if (best_piece < 0)
        throw Error(ErrorCode::bad_scene, where + ": piece " + spec.piece.value_or("?") + " does not exist after cutting",
                    "name one of the garment's pieces");
      const double distance = std::sqrt(best);
      const double limit = ctx.options.has("max_distance") ? ctx.options.number("max_distance") : 3.0 * mean_edge[best_piece];
      Piece& piece = garment.pieces[best_piece];
      if (distance > limit)
        throw Error(ErrorCode::bad_scene,
                    where + ": point " + format_point(spec.point) + " is " + format_mm(distance) +
                        " from the nearest vertex (vertex " + std::to_string(best_vertex) + " of piece " + piece.name +
                        " at " + format_point(piece.mesh.positions[best_vertex]) + "), more than " + format_mm(limit),
                    "the anchor is off the surface: check its coordinates and the scene's \"units\", or raise anchoring.max_distance");
      for (const auto& other : piece.anchors)
        if (other.vertex == best_vertex)
          throw Error(ErrorCode::bad_scene,
                      where + ": snaps to vertex " + std::to_string(best_vertex) + " of piece " + piece.name +
                          ", which another anchor already prescribes",
                      "anchors closer than an edge length contradict each other; merge them or move one");
      Anchor anchor;
      anchor.target = spec.target;
      anchor.value = spec.value;
      anchor.point = spec.point;
      anchor.vertex = best_vertex;
      anchor.snap_distance = distance;
      piece.anchors.push_back(anchor);
      placed.push_back({{"piece", piece.name}, {"vertex", best_vertex}, {"distance_mm", distance},
                        {spec.target == AnchorTarget::pressure ? "pressure_pa" : "strain", spec.value}});
      // On a seam, the pressure is the sewn node's, over every piece it joins (in the solve and
      // in the patterns' wear figures alike); the figure names the seam.
      if (const Seam* seam = seam_at(garment, piece, best_vertex); seam && spec.target == AnchorTarget::pressure)
        placed.back()["seam"] = seam->name;
    }
    ctx.record.figures["anchors"] = placed;
  }

 private:
  // Each pressure region must hold a vertex the pressure map counts (off the openings): an
  // empty one would ask a mean over nothing.
  static void place_regions(StageContext& ctx) {
    Garment& garment = ctx.garment;
    nlohmann::json regions = nlohmann::json::array();
    for (size_t i = 0; i < ctx.scene.pressure_regions.size(); ++i) {
      const PressureRegion& region = ctx.scene.pressure_regions[i];
      const auto in_region = region_vertices(garment, region);
      int vertices = 0;
      nlohmann::json pieces = nlohmann::json::array();
      for (size_t p = 0; p < garment.pieces.size(); ++p) {
        int n = 0;
        for (std::uint8_t in : in_region[p]) n += in;
        if (n > 0) pieces.push_back(garment.pieces[p].name);
        vertices += n;
      }
      if (vertices == 0) {
        const std::string where = "pressure_regions[" + std::to_string(i) + "] ('" + region.name + "')";
        if (region.shape == RegionShape::band) {
          double lo = INFINITY, hi = -INFINITY;
          for (const Piece& piece : garment.pieces)
            for (const Vec3& x : piece.mesh.positions) {
              lo = std::min(lo, x.dot(region.up));
              hi = std::max(hi, x.dot(region.up));
            }
          throw Error(ErrorCode::bad_scene,
                      where + ": no vertex of the garment off its openings lies between heights " + format_mm(region.from) +
                          " and " + format_mm(region.to) + " along up; the garment spans " + format_mm(lo) + " to " +
                          format_mm(hi),
                      "heights are the mesh coordinates along the scene's \"up\", in the scene's units: move the band "
                      "onto the garment, or widen it past an edge length");
        }
        throw Error(ErrorCode::bad_scene,
                    where + ": no vertex of the garment off its openings lies within " + format_mm(region.radius) + " of " +
                        format_point(region.center),
                    "the point is in the scene's units: move the ball onto the garment, or give it a radius past an "
                    "edge length");
      }
      garment.pressure_regions.push_back(region);
      regions.push_back({{"name", region.name}, {"pressure_pa", region.value}, {"vertices", vertices}, {"pieces", pieces}});
    }
    if (!regions.empty()) ctx.record.figures["pressure_regions"] = regions;
  }

  StageInfo info_;
};

}  // namespace

std::unique_ptr<Stage> make_anchors_place_stage() { return std::make_unique<AnchorsPlaceStage>(); }

}  // namespace pattern::stages
