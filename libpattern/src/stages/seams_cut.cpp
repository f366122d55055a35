// seams.cut: cut the imported body into pieces along the scene's region and seam curves.
//
// The "cut" section holds nested objects (region, curves, pieces), which options.h cannot type
// yet: they are declared below for `pattern stages`, and parsed and checked here from the raw
// section, strictly (unknown keys are errors), with the simple options read as usual.
#include <algorithm>
#include <cstdio>

#include "pattern/error.h"
#include "pattern/io/import_mesh.h"
#include "pattern/mesh/cut.h"
#include "pattern/units.h"
#include "stages/stages.h"

namespace pattern::stages {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& key, const std::string& what, const std::string& hint) {
  throw Error(ErrorCode::bad_scene, "cut." + key + ": " + what, hint);
}

void refuse_unknown(const json& object, const std::string& key, const std::vector<std::string>& allowed) {
  if (!object.is_object()) fail(key, "is " + std::string(object.type_name()) + ", not an object", "see docs/remesh_and_cut.md");
  for (const auto& [name, value] : object.items())
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(key, "unknown key \"" + name + "\"", "allowed keys: " + list);
    }
}

Vec3 point_of(const json& value, const std::string& key, double scale) {
  if (!value.is_array() || value.size() != 3)
    fail(key, "is " + value.dump() + ", not a point [x, y, z]", "give three numbers in the scene's units");
  Vec3 p;
  for (int i = 0; i < 3; ++i) {
    if (!value[i].is_number()) fail(key, "holds " + value[i].dump() + ", not a number", "give three numbers");
    p[i] = value[i].get<double>() * scale;
  }
  if (!p.allFinite()) fail(key, "is not finite", "give finite numbers");
  return p;
}

std::string text_of(const json& value, const std::string& key) {
  if (!value.is_string() || value.get<std::string>().empty()) fail(key, "must be a non-empty string", "a name");
  return value.get<std::string>();
}

struct CutSection {
  CutOptions options;
  std::vector<std::string> groups;
};

CutSection parse_section(const json& section, double scale) {
  CutSection out;
  if (!section.is_object()) return out;
  refuse_unknown(section, "", {"region", "curves", "pieces", "max_snap_distance", "reach_distance",
                               "plane_snap_fraction", "default_name"});
  if (section.contains("region")) {
    const json& region = section["region"];
    refuse_unknown(region, "region", {"groups", "planes", "seed"});
    if (region.contains("groups")) {
      const json& groups = region["groups"];
      if (!groups.is_array() || groups.empty()) fail("region.groups", "must be a non-empty list of names", "e.g. [\"helper-tights\"]");
      for (size_t i = 0; i < groups.size(); ++i) out.groups.push_back(text_of(groups[i], "region.groups[" + std::to_string(i) + "]"));
    }
    if (region.contains("planes")) {
      const json& planes = region["planes"];
      if (!planes.is_array()) fail("region.planes", "must be a list of {point, normal}", "see docs/remesh_and_cut.md");
      for (size_t i = 0; i < planes.size(); ++i) {
        const std::string key = "region.planes[" + std::to_string(i) + "]";
        refuse_unknown(planes[i], key, {"point", "normal"});
        if (!planes[i].contains("point") || !planes[i].contains("normal"))
          fail(key, "needs a point and a normal", "the normal points into the part to keep");
        CutPlane plane;
        plane.point = point_of(planes[i]["point"], key + ".point", scale);
        plane.normal = point_of(planes[i]["normal"], key + ".normal", 1.0);
        if (plane.normal.norm() == 0) fail(key + ".normal", "is zero", "the normal points into the part to keep");
        out.options.planes.push_back(plane);
      }
    }
    if (region.contains("seed")) out.options.seed = point_of(region["seed"], "region.seed", scale);
  }
  if (section.contains("curves")) {
    const json& curves = section["curves"];
    if (!curves.is_array()) fail("curves", "must be a list of {name, points}", "see docs/remesh_and_cut.md");
    for (size_t i = 0; i < curves.size(); ++i) {
      const std::string key = "curves[" + std::to_string(i) + "]";
      refuse_unknown(curves[i], key, {"name", "points", "closed"});
      SeamCurve curve;
      curve.name = curves[i].contains("name") ? text_of(curves[i]["name"], key + ".name") : "curve " + std::to_string(i + 1);
      if (!curves[i].contains("points") || !curves[i]["points"].is_array())
        fail(key + ".points", "must be a list of points [[x, y, z], ...]", "in the scene's units, on the surface");
      const json& points = curves[i]["points"];
      for (size_t k = 0; k < points.size(); ++k)
        curve.points.push_back(point_of(points[k], key + ".points[" + std::to_string(k) + "]", scale));
      if (curves[i].contains("closed")) {
        if (!curves[i]["closed"].is_boolean()) fail(key + ".closed", "must be true or false", "true for a loop");
        curve.closed = curves[i]["closed"].get<bool>();
      }
      for (const auto& other : out.options.curves)
        if (other.name == curve.name) fail(key + ".name", "\"" + curve.name + "\" is used twice", "name each curve once");
      out.options.curves.push_back(std::move(curve));
    }
  }
  if (section.contains("pieces")) {
    const json& pieces = section["pieces"];
    if (!pieces.is_array()) fail("pieces", "must be a list of {name, point}", "see docs/remesh_and_cut.md");
    for (size_t i = 0; i < pieces.size(); ++i) {
      const std::string key = "pieces[" + std::to_string(i) + "]";
      refuse_unknown(pieces[i], key, {"name", "point"});
      if (!pieces[i].contains("name") || !pieces[i].contains("point"))
        fail(key, "needs a name and a point", "the piece nearest the point gets the name");
      PieceSeed seed{text_of(pieces[i]["name"], key + ".name"), point_of(pieces[i]["point"], key + ".point", scale)};
      for (const auto& other : out.options.names)
        if (other.name == seed.name) fail(key + ".name", "\"" + seed.name + "\" is used twice", "name each piece once");
      out.options.names.push_back(std::move(seed));
    }
  }
  return out;
}

class SeamsCutStage final : public Stage {
 public:
  SeamsCutStage() {
    info_.name = "seams.cut";
    info_.summary = "cut a body region into pieces along seam curves";
    info_.section = "cut";
    // region, curves and pieces are JSON objects and lists of objects, checked by
    // parse_section() with their keys in the messages.
    info_.options = {
        {.name = "region", .type = OptionType::json, .default_value = nullptr, .min = {}, .max = {},
         .choices = {}, .unit = "scene units",
         .help = "{groups: [names], planes: [{point, normal}], seed: [x, y, z]}: the part of the body to cut"},
        {.name = "curves", .type = OptionType::json, .default_value = nullptr, .min = {}, .max = {},
         .choices = {}, .unit = "scene units",
         .help = "[{name, points: [[x, y, z], ...], closed}]: seam curves on the surface"},
        {.name = "pieces", .type = OptionType::json, .default_value = nullptr, .min = {}, .max = {},
         .choices = {}, .unit = "scene units", .help = "[{name, point}]: the piece nearest each point gets its name"},
        {.name = "max_snap_distance", .type = OptionType::number, .default_value = nullptr, .min = 0.0,
         .max = 1e4, .choices = {}, .unit = "mm",
         .help = "largest distance of a curve point from the surface; absent: twice the mean edge length"},
        {.name = "reach_distance", .type = OptionType::number, .default_value = nullptr, .min = 0.0, .max = 1e4,
         .choices = {}, .unit = "mm",
         .help = "how far an open curve's end may be moved onto a boundary or seam; absent: max_snap_distance"},
        {.name = "plane_snap_fraction", .type = OptionType::number, .default_value = 0.05, .min = 0.0,
         .max = 0.45, .choices = {}, .unit = "",
         .help = "vertices this fraction of the mean edge length from a cut plane move onto it"},
        {.name = "default_name", .type = OptionType::string, .default_value = nullptr, .min = {}, .max = {},
         .choices = {}, .unit = "", .help = "unnamed pieces are <default_name>_<k>; absent: the source piece's name"},
    };
    info_.needs = {std::string(facts::valid_mesh)};
    info_.provides = {std::string(facts::pieces_cut), std::string(facts::valid_mesh)};
  }
  const StageInfo& info() const override { return info_; }

  std::optional<std::string> not_needed(const Scene& scene, const Options&) const override {
    if (!scene.sections.contains("cut")) return "the scene has no \"cut\" section";
    return std::nullopt;
  }

  void run(StageContext& ctx) const override {
    Garment& garment = ctx.garment;
    const double scale = millimetres_per(ctx.scene.units);
    const json section = ctx.scene.sections.contains("cut") ? ctx.scene.sections["cut"] : json::object();
    CutSection parsed = parse_section(section, scale);
    CutOptions& options = parsed.options;
    if (section.contains("max_snap_distance")) options.max_snap_distance = section["max_snap_distance"].get<double>();
    if (section.contains("reach_distance")) options.reach_distance = section["reach_distance"].get<double>();
    if (section.contains("plane_snap_fraction")) options.plane_snap_fraction = section["plane_snap_fraction"].get<double>();

    // The input: the pieces as imported, or the named groups of their files.
    TriangleMesh input;
    std::string what;
    auto append = [&](const TriangleMesh& mesh, const std::string& name) {
      const int offset = input.vertex_count();
      input.positions.insert(input.positions.end(), mesh.positions.begin(), mesh.positions.end());
      for (const auto& t : mesh.triangles) input.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
      what += (what.empty() ? "" : " + ") + name;
    };
    if (!parsed.groups.empty()) {
      for (const auto& spec : ctx.scene.pieces)
        for (const auto& group : parsed.groups) {
          ImportOptions import;
          import.scale = scale;
          import.group = group;
          const ImportResult imported = import_mesh(spec.mesh, import);
          append(imported.mesh, imported.source);
        }
    } else {
      for (const auto& piece : garment.pieces) append(piece.mesh, piece.source.empty() ? piece.name : piece.source);
    }
    if (input.triangles.empty())
      throw Error(ErrorCode::bad_scene, "the region is empty: there is no mesh to cut", "import a piece first");
    if (section.contains("default_name")) options.default_name = section["default_name"].get<std::string>();
    else if (garment.pieces.size() == 1) options.default_name = garment.pieces[0].name;

    const CutResult result = cut_into_pieces(input, options, what);
    for (const auto& w : result.warnings) ctx.warn(w);

    const std::string source = what;
    garment.pieces.clear();
    garment.seams.clear();
    garment.sewn_nodes.clear();
    json pieces = json::array();
    for (const auto& cut : result.pieces) {
      Piece piece = make_piece(cut.name, cut.mesh, source + " cut '" + cut.name + "'");
      pieces.push_back({{"name", piece.name},
                        {"faces", piece.mesh.face_count()},
                        {"vertices", piece.mesh.vertex_count()},
                        {"boundary_loops", piece.topology.boundary_loops.size()},
                        {"cut_boundary_edges", cut.cut_boundary_edges}});
      ctx.piece_report(piece.name)["cut"] = {{"faces", piece.mesh.face_count()},
                                             {"boundary_loops", piece.topology.boundary_loops.size()},
                                             {"cut_boundary_edges", cut.cut_boundary_edges}};
      garment.pieces.push_back(std::move(piece));
    }
    json curves = json::array();
    for (const auto& curve : result.curves)
      curves.push_back({{"name", curve.name},
                        {"vertices", curve.vertices.size()},
                        {"length_mm", curve.length},
                        {"cut_edges", curve.cut_edges},
                        {"max_snap_distance_mm", curve.max_snap_distance}});
    ctx.record.figures["region_faces"] = result.region_faces;
    ctx.record.figures["dropped_components"] = result.dropped_components;
    ctx.record.figures["curves"] = curves;
    ctx.record.figures["pieces"] = pieces;
  }

 private:
  StageInfo info_;
};

}  // namespace

std::unique_ptr<Stage> make_seams_cut_stage() { return std::make_unique<SeamsCutStage>(); }

}  // namespace pattern::stages
