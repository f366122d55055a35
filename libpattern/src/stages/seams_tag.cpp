#include <array>
#include <string>

#include "pattern/error.h"
#include "pattern/io/output_dir.h"
#include "pattern/io/scene.h"
#include "pattern/mesh/cut.h"
#include "pattern/mesh/geometry.h"
#include "pattern/mesh/sew.h"
#include "stages/stages.h"

namespace pattern::stages {
namespace {

// A PLY of every piece on the body, faces coloured by piece, and the boundary edges as PLY
// edge elements: sewn edges coloured by seam, edges sewn to a band magenta, free edges black.
// A designer checks the cut in any mesh viewer (MeshLab shows edges) before solving.
std::string seams_preview_ply(const Garment& garment) {
  static const std::array<std::array<int, 3>, 8> palette{{{230, 159, 0}, {86, 180, 233}, {0, 158, 115}, {240, 228, 66},
                                                           {0, 114, 178}, {213, 94, 0}, {204, 121, 167}, {150, 150, 150}}};
  size_t vertices = 0, faces = 0, edges = 0;
  for (const auto& piece : garment.pieces) {
    vertices += piece.mesh.positions.size();
    faces += piece.mesh.triangles.size();
    for (auto kind : piece.edge_kind) edges += kind != EdgeKind::interior;
  }
  std::string out = "ply\nformat ascii 1.0\ncomment libpattern seams.tag preview: faces by piece, sewn edges by seam, bands magenta, free edges black\n";
  out += "element vertex " + std::to_string(vertices) + "\nproperty double x\nproperty double y\nproperty double z\n";
  out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out += "element face " + std::to_string(faces) + "\nproperty list uchar int vertex_indices\n";
  out += "element edge " + std::to_string(edges) + "\nproperty int vertex1\nproperty int vertex2\n";
  out += "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  auto rgb = [](const std::array<int, 3>& c) {
    return std::to_string(c[0]) + " " + std::to_string(c[1]) + " " + std::to_string(c[2]);
  };
  for (size_t p = 0; p < garment.pieces.size(); ++p)
    for (const auto& v : garment.pieces[p].mesh.positions)
      out += full_precision(v.x()) + " " + full_precision(v.y()) + " " + full_precision(v.z()) + " " + rgb(palette[p % 8]) + "\n";
  size_t base = 0;
  for (const auto& piece : garment.pieces) {
    for (const auto& t : piece.mesh.triangles)
      out += "3 " + std::to_string(base + t[0]) + " " + std::to_string(base + t[1]) + " " + std::to_string(base + t[2]) + "\n";
    base += piece.mesh.positions.size();
  }
  base = 0;
  for (const auto& piece : garment.pieces) {
    for (int e = 0; e < piece.topology.edge_count(); ++e) {
      if (piece.edge_kind[e] == EdgeKind::interior) continue;
      // The palette has no magenta, so a band never looks like a seam.
      const std::array<int, 3> colour = piece.edge_kind[e] == EdgeKind::free ? std::array<int, 3>{0, 0, 0}
                                        : piece.edge_seam[e] < 0             ? std::array<int, 3>{255, 0, 255}
                                                                             : palette[(piece.edge_seam[e] + 5) % 8];
      out += std::to_string(base + piece.topology.edges[e][0]) + " " + std::to_string(base + piece.topology.edges[e][1]) + " " +
             rgb(colour) + "\n";
    }
    base += piece.mesh.positions.size();
  }
  return out;
}

class SeamsTagStage final : public Stage {
 public:
  SeamsTagStage() {
    info_.name = "seams.tag";
    info_.summary = "classify boundary edges as sewn or free: coincident boundaries are sewn, and openings with a band";
    info_.section = "sewing";
    info_.options = {
        {.name = "tolerance",
         .type = OptionType::number,
         .default_value = 1e-3,
         .min = 0.0,
         .max = 10.0,
         .choices = {},
         .unit = "mm",
         .help = "boundary vertices closer than this coincide and are sewn together"},
    };
    info_.needs = {std::string(facts::valid_mesh)};
    info_.provides = {std::string(facts::edge_kinds)};
  }
  const StageInfo& info() const override { return info_; }

  void run(StageContext& ctx) const override {
    Garment& garment = ctx.garment;
    auto unsew = [&] {
      for (auto& piece : garment.pieces) piece.reset_edge_kinds();
      garment.seams.clear();
      garment.sewn_nodes.clear();
    };
    if (ctx.scene.seam_mode == SeamMode::none && ctx.scene.bands.empty()) {
      // Still "provides" edge kinds: mesh.validate already classified every boundary edge free.
      unsew();
      ctx.skip("the scene has no seams: every boundary edge stays free, no sewing terms");
      return;
    }
    SewOptions options;
    options.tolerance = ctx.options.number("tolerance");
    if (ctx.scene.seam_mode == SeamMode::listed)
      for (const auto& spec : ctx.scene.seams) {
        const int a = garment.piece_index(spec.piece_a), b = garment.piece_index(spec.piece_b);
        if (a < 0 || b < 0)
          throw Error(ErrorCode::bad_scene, "seam " + spec.name + " names a piece the garment does not have",
                      "after seams.cut, the pieces are named by the cut");
        options.pairs.push_back({a, b, spec.name});
      }
    SewResult result;
    if (ctx.scene.seam_mode == SeamMode::none) unsew();  // bands only
    else result = sew_coincident_boundaries(garment, options);
    for (const auto& w : result.warnings) ctx.warn(w);
    if (ctx.scene.seam_mode == SeamMode::listed)
      for (const auto& spec : ctx.scene.seams) {
        bool found = false;
        for (const auto& seam : garment.seams) found |= seam.name.rfind(spec.name, 0) == 0;
        if (!found)
          throw Error(ErrorCode::bad_scene,
                      "seam " + spec.name + ": no boundary edges of " + spec.piece_a + " and " + spec.piece_b + " coincide",
                      "sewn boundaries must share vertices (within sewing.tolerance = " + std::to_string(options.tolerance) +
                          " mm); check the pieces' placement or raise the tolerance");
      }
    if (ctx.scene.seam_mode == SeamMode::automatic && result.seams == 0)
      ctx.warn("\"seams\": \"auto\" found no coincident boundaries: every boundary edge stays free");

    nlohmann::json seams = nlohmann::json::array();
    for (const auto& seam : garment.seams) {
      auto side_length = [&](const Seam::Side& side) {
        const auto& piece = garment.pieces[side.piece];
        double length = 0;
        for (int e : side.edges)
          length += (piece.mesh.positions[piece.topology.edges[e][0]] - piece.mesh.positions[piece.topology.edges[e][1]]).norm();
        return length;
      };
      seams.push_back({{"name", seam.name},
                       {"pieces", {garment.pieces[seam.side_a.piece].name, garment.pieces[seam.side_b.piece].name}},
                       {"edges", seam.side_a.edges.size()},
                       {"length_mm", side_length(seam.side_a)}});
    }
    ctx.record.figures["seams"] = seams;

    // Bands after the seams: an opening is taken whole across the seams' ends.
    std::vector<BandRequest> requests;
    for (const auto& band : ctx.scene.bands) requests.push_back({band.name, band.point});
    const std::vector<BandRun> bands = sew_openings_to_bands(garment, requests);
    nlohmann::json band_figures = nlohmann::json::array();
    for (const auto& band : bands) {
      nlohmann::json pieces = nlohmann::json::array();
      for (int p : band.pieces) pieces.push_back(garment.pieces[p].name);
      band_figures.push_back({{"name", band.name},
                              {"pieces", pieces},
                              {"edges", band.edges.size()},
                              {"length_mm", band.length},
                              {"point_distance_mm", band.distance}});
    }
    ctx.record.figures["bands"] = band_figures;
    write_text_file(ctx.output.file("seams_preview.ply"), seams_preview_ply(garment));
    ctx.record.figures["preview"] = "seams_preview.ply";
    ctx.record.figures["sewn_nodes"] = result.sewn_nodes;
    for (const auto& piece : garment.pieces) {
      int sewn = 0, free = 0, band = 0;
      for (size_t e = 0; e < piece.edge_kind.size(); ++e) {
        sewn += piece.edge_kind[e] == EdgeKind::sewn;
        free += piece.edge_kind[e] == EdgeKind::free;
        band += piece.edge_kind[e] == EdgeKind::sewn && piece.edge_seam[e] < 0;
      }
      // sewn_edges counts the band edges too: both are unstretched bars for the solver.
      ctx.piece_report(piece.name)["seams"] = {{"sewn_edges", sewn}, {"band_edges", band}, {"free_edges", free}};
    }
  }

 private:
  StageInfo info_;
};

}  // namespace

std::unique_ptr<Stage> make_seams_tag_stage() { return std::make_unique<SeamsTagStage>(); }

}  // namespace pattern::stages
