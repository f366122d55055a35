#include "pattern/io/scene.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include "pattern/error.h"
#include "pattern/format.h"

namespace pattern {

namespace fs = std::filesystem;
using nlohmann::json;

const std::vector<std::string>& scene_structural_keys() {
  static const std::vector<std::string> keys{"version",  "units",           "up",       "pieces",
                                             "seams",    "bands",           "anchors",  "pressure_regions",
                                             "material", "baselines",       "output"};
  return keys;
}

namespace {

[[noreturn]] void fail(const std::string& key, const std::string& what, const std::string& hint) {
  throw Error(ErrorCode::bad_scene, key + ": " + what, hint);
}

std::string type_of(const json& j) { return j.type_name(); }

void refuse_unknown(const json& object, const std::string& where, const std::vector<std::string>& allowed) {
  for (const auto& [key, value] : object.items())
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(where + "." + key, "unknown key", "allowed keys here: " + list);
    }
}

const json& require(const json& object, const std::string& key, const std::string& where, const char* hint) {
  if (!object.contains(key)) fail(where.empty() ? key : where + "." + key, "is missing", hint);
  return object.at(key);
}

std::string get_string(const json& value, const std::string& key) {
  if (!value.is_string()) fail(key, "is " + type_of(value) + ", not a string", "write it in double quotes");
  return value.get<std::string>();
}

double get_number(const json& value, const std::string& key, double min, const std::string& unit) {
  if (!value.is_number()) fail(key, "is " + type_of(value) + ", not a number", "give a number in " + unit);
  const double x = value.get<double>();
  if (!std::isfinite(x) || x < min)
    fail(key, "is " + value.dump() + ", must be a finite number >= " + std::to_string(min), "give a number in " + unit);
  return x;
}

// "up": an axis ("+y", "-z", "x" for "+x") or a direction [x, y, z]; unit length.
Vec3 parse_up(const json& value) {
  const char* hint = "give the body's up in the mesh files' axes: \"+z\" (the default), \"+y\" (MakeHuman's "
                     "meshes), ..., or a direction [x, y, z]";
  if (value.is_string()) {
    std::string axis = value.get<std::string>();
    double sign = 1.0;
    if (axis.size() == 2 && (axis[0] == '+' || axis[0] == '-')) {
      sign = axis[0] == '-' ? -1.0 : 1.0;
      axis = axis.substr(1);
    }
    if (axis == "x") return sign * Vec3::UnitX();
    if (axis == "y") return sign * Vec3::UnitY();
    if (axis == "z") return sign * Vec3::UnitZ();
    fail("up", "is " + value.dump() + ", not one of +x, -x, +y, -y, +z, -z", hint);
  }
  if (!value.is_array() || value.size() != 3) fail("up", "is " + value.dump() + ", not an axis or a direction", hint);
  Vec3 d;
  for (int i = 0; i < 3; ++i) {
    if (!value[i].is_number() || !std::isfinite(value[i].get<double>()))
      fail("up[" + std::to_string(i) + "]", "is " + value[i].dump() + ", not a finite number", hint);
    d[i] = value[i].get<double>();
  }
  // Scaled first, so that [1e200, 0, 0] and [1e-13, 0, 0] are directions like [1, 0, 0].
  const double largest = d.cwiseAbs().maxCoeff();
  if (!(largest > 0)) fail("up", "is " + value.dump() + ", a direction of length 0", hint);
  return (d / largest).normalized();
}

// `object`'s "pressure" in its "unit" (Pa by default, or mmHg), in Pa.
double get_pressure(const json& object, const std::string& where) {
  PressureUnit unit = PressureUnit::pa;
  if (object.contains("unit")) {
    const auto u = parse_pressure_unit(get_string(object["unit"], where + ".unit"));
    if (!u) fail(where + ".unit", "is " + object["unit"].dump() + ", not Pa or mmHg", "1 mmHg = 133.322 Pa");
    unit = *u;
  }
  return get_number(object["pressure"], where + ".pressure", 0.0, to_string(unit).data()) * pascals_per(unit);
}

Vec3 get_point(const json& value, const std::string& key, double scale) {
  if (!value.is_array() || value.size() != 3)
    fail(key, "must be a list of 3 numbers [x, y, z]", "give the point in the scene's units");
  Vec3 p;
  for (int i = 0; i < 3; ++i) {
    if (!value[i].is_number() || !std::isfinite(value[i].get<double>()))
      fail(key + "[" + std::to_string(i) + "]", "is " + value[i].dump() + ", not a finite number", "give the point in the scene's units");
    p[i] = value[i].get<double>() * scale;
  }
  return p;
}

// ---- The cut section ----------------------------------------------------------------------

[[noreturn]] void fail_cut(const std::string& key, const std::string& what, const std::string& hint) {
  throw Error(ErrorCode::bad_scene, (key.empty() ? std::string("cut") : "cut." + key) + ": " + what, hint);
}

void refuse_unknown_cut(const json& object, const std::string& key, const std::vector<std::string>& allowed) {
  if (!object.is_object())
    fail_cut(key, "is " + std::string(object.type_name()) + ", not an object", "see docs/remesh_and_cut.md");
  for (const auto& [name, value] : object.items())
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail_cut(key, "unknown key \"" + name + "\"", "allowed keys: " + list);
    }
}

Vec3 cut_point(const json& value, const std::string& key, double scale) {
  if (!value.is_array() || value.size() != 3)
    fail_cut(key, "is " + value.dump() + ", not a point [x, y, z]", "give three numbers in the scene's units");
  Vec3 p;
  for (int i = 0; i < 3; ++i) {
    if (!value[i].is_number()) fail_cut(key, "holds " + value[i].dump() + ", not a number", "give three numbers");
    p[i] = value[i].get<double>() * scale;
  }
  if (!p.allFinite()) fail_cut(key, "is not finite", "give finite numbers");
  return p;
}

std::string cut_text(const json& value, const std::string& key) {
  if (!value.is_string() || value.get<std::string>().empty()) fail_cut(key, "must be a non-empty string", "a name");
  return value.get<std::string>();
}

double cut_number(const json& section, const std::string& key) {
  const json& value = section[key];
  if (!value.is_number() || !std::isfinite(value.get<double>()) || value.get<double>() < 0)
    fail_cut(key, "is " + value.dump() + ", not a number >= 0", "see `pattern stages` for its range and unit");
  return value.get<double>();
}

}  // namespace

CutOptions parse_cut_section(const json& section, LengthUnit units) {
  const double scale = millimetres_per(units);
  CutOptions out;
  if (section.is_null()) return out;
  refuse_unknown_cut(section, "", {"region", "curves", "pieces", "max_snap_distance", "reach_distance",
                                   "plane_snap_fraction", "default_name"});
  if (section.contains("region")) {
    const json& region = section["region"];
    // Groups used to be selected here, by re-reading the mesh files behind io.import's back
    // (and mesh.validate's): say where they went rather than only "unknown key".
    if (region.is_object() && region.contains("groups"))
      fail_cut("region.groups", "is no longer read: the cut works on the pieces as imported and validated",
               "select the group on the piece instead: \"pieces\": [{\"name\": ..., \"mesh\": ..., \"group\": "
               "\"helper-tights\"}]; for several groups of one file, give one piece per group");
    refuse_unknown_cut(region, "region", {"planes", "seed"});
    if (region.contains("planes")) {
      const json& planes = region["planes"];
      if (!planes.is_array()) fail_cut("region.planes", "must be a list of {point, normal}", "see docs/remesh_and_cut.md");
      for (size_t i = 0; i < planes.size(); ++i) {
        const std::string key = "region.planes[" + std::to_string(i) + "]";
        refuse_unknown_cut(planes[i], key, {"point", "normal"});
        if (!planes[i].contains("point") || !planes[i].contains("normal"))
          fail_cut(key, "needs a point and a normal", "the normal points into the part to keep");
        CutPlane plane;
        plane.point = cut_point(planes[i]["point"], key + ".point", scale);
        plane.normal = cut_point(planes[i]["normal"], key + ".normal", 1.0);
        if (plane.normal.norm() == 0) fail_cut(key + ".normal", "is zero", "the normal points into the part to keep");
        out.planes.push_back(plane);
      }
    }
    if (region.contains("seed")) out.seed = cut_point(region["seed"], "region.seed", scale);
  }
  if (section.contains("curves")) {
    const json& curves = section["curves"];
    if (!curves.is_array()) fail_cut("curves", "must be a list of {name, points}", "see docs/remesh_and_cut.md");
    for (size_t i = 0; i < curves.size(); ++i) {
      const std::string key = "curves[" + std::to_string(i) + "]";
      refuse_unknown_cut(curves[i], key, {"name", "points", "closed"});
      SeamCurve curve;
      curve.name = curves[i].contains("name") ? cut_text(curves[i]["name"], key + ".name") : "curve " + std::to_string(i + 1);
      if (!curves[i].contains("points") || !curves[i]["points"].is_array())
        fail_cut(key + ".points", "must be a list of points [[x, y, z], ...]", "in the scene's units, on the surface");
      const json& points = curves[i]["points"];
      for (size_t k = 0; k < points.size(); ++k)
        curve.points.push_back(cut_point(points[k], key + ".points[" + std::to_string(k) + "]", scale));
      if (curves[i].contains("closed")) {
        if (!curves[i]["closed"].is_boolean()) fail_cut(key + ".closed", "must be true or false", "true for a loop");
        curve.closed = curves[i]["closed"].get<bool>();
      }
      for (const auto& other : out.curves)
        if (other.name == curve.name) fail_cut(key + ".name", "\"" + curve.name + "\" is used twice", "name each curve once");
      out.curves.push_back(std::move(curve));
    }
  }
  if (section.contains("pieces")) {
    const json& pieces = section["pieces"];
    if (!pieces.is_array()) fail_cut("pieces", "must be a list of {name, point}", "see docs/remesh_and_cut.md");
    for (size_t i = 0; i < pieces.size(); ++i) {
      const std::string key = "pieces[" + std::to_string(i) + "]";
      refuse_unknown_cut(pieces[i], key, {"name", "point"});
      if (!pieces[i].contains("name") || !pieces[i].contains("point"))
        fail_cut(key, "needs a name and a point", "the piece nearest the point gets the name");
      PieceSeed seed{cut_text(pieces[i]["name"], key + ".name"), cut_point(pieces[i]["point"], key + ".point", scale)};
      for (const auto& other : out.names)
        if (other.name == seed.name) fail_cut(key + ".name", "\"" + seed.name + "\" is used twice", "name each piece once");
      out.names.push_back(std::move(seed));
    }
  }
  // The simple options are also declared as OptionSpecs, so the pipeline has checked their
  // ranges before seams.cut runs; here only their type matters.
  if (section.contains("max_snap_distance")) out.max_snap_distance = cut_number(section, "max_snap_distance");
  if (section.contains("reach_distance")) out.reach_distance = cut_number(section, "reach_distance");
  if (section.contains("plane_snap_fraction")) out.plane_snap_fraction = cut_number(section, "plane_snap_fraction");
  if (section.contains("default_name")) out.default_name = cut_text(section["default_name"], "default_name");
  return out;
}

namespace {

const std::vector<std::string> known_repairs{"drop_degenerate", "drop_unreferenced", "orient", "split_nonmanifold",
                                             "largest_component"};

}  // namespace

Scene parse_scene(const json& j, const fs::path& base_dir, const fs::path& file) {
  if (!j.is_object()) fail("scene", "is " + type_of(j) + ", not a JSON object", "see docs/scene.md for the format");
  Scene scene;
  scene.file = file;
  scene.base_dir = base_dir;

  if (j.contains("version")) {
    if (!j["version"].is_number_integer() || j["version"].get<int>() != 1)
      fail("version", "is " + j["version"].dump() + "; this build reads version 1", "set \"version\": 1");
  }

  const auto& units = require(j, "units", "", "state the unit of the mesh files: \"units\": \"mm\" (or cm, dm, m)");
  const auto unit = parse_length_unit(get_string(units, "units"));
  if (!unit) fail("units", "is \"" + units.get<std::string>() + "\", not one of mm, cm, dm, m", "MakeHuman meshes are in dm");
  scene.units = *unit;
  const double scale = millimetres_per(scene.units);
  if (j.contains("up")) scene.up = parse_up(j["up"]);

  const auto& pieces = require(j, "pieces", "", "list the pieces: \"pieces\": [{\"name\": \"sleeve\", \"mesh\": \"sleeve.obj\"}]");
  if (!pieces.is_array() || pieces.empty()) fail("pieces", "must be a non-empty list", "give at least one piece");
  static const std::regex name_pattern("[A-Za-z0-9][A-Za-z0-9_.-]*");
  for (size_t i = 0; i < pieces.size(); ++i) {
    const std::string where = "pieces[" + std::to_string(i) + "]";
    const auto& p = pieces[i];
    if (!p.is_object()) fail(where, "is " + type_of(p) + ", not an object", "give {\"name\": ..., \"mesh\": ...}");
    refuse_unknown(p, where, {"name", "mesh", "group", "repair"});
    PieceSpec spec;
    spec.name = get_string(require(p, "name", where, "name the piece; the name becomes its output folder"), where + ".name");
    if (!std::regex_match(spec.name, name_pattern))
      fail(where + ".name", "\"" + spec.name + "\" is not a valid piece name",
           "use letters, digits, '_', '-' and '.', starting with a letter or digit (it becomes a folder name)");
    for (const auto& other : scene.pieces)
      if (other.name == spec.name) fail(where + ".name", "\"" + spec.name + "\" is used by two pieces", "give each piece its own name");
    const std::string mesh = get_string(require(p, "mesh", where, "give the mesh file, relative to the scene file"), where + ".mesh");
    spec.mesh = (base_dir / mesh).lexically_normal();
    std::error_code ec;
    if (!fs::is_regular_file(spec.mesh, ec))
      fail(where + ".mesh", "file " + spec.mesh.string() + " does not exist",
           "paths are relative to the scene file's folder (" + base_dir.string() + ")");
    if (p.contains("group")) spec.group = get_string(p["group"], where + ".group");
    if (p.contains("repair")) {
      if (!p["repair"].is_array()) fail(where + ".repair", "must be a list", "e.g. [\"drop_degenerate\", \"orient\"]");
      for (const auto& r : p["repair"]) {
        const auto name = get_string(r, where + ".repair");
        if (std::find(known_repairs.begin(), known_repairs.end(), name) == known_repairs.end())
          fail(where + ".repair", "\"" + name + "\" is not a known repair",
               "known repairs: drop_degenerate, drop_unreferenced, orient, split_nonmanifold, largest_component");
        spec.repair.push_back(name);
      }
    }
    scene.pieces.push_back(std::move(spec));
  }
  auto check_piece = [&](const std::string& name, const std::string& key) {
    for (const auto& p : scene.pieces)
      if (p.name == name) return;
    fail(key, "names piece \"" + name + "\", which the scene does not have", "use one of the names under \"pieces\"");
  };

  if (j.contains("seams")) {
    const auto& seams = j["seams"];
    if (seams.is_string()) {
      const auto mode = seams.get<std::string>();
      if (mode == "auto") scene.seam_mode = SeamMode::automatic;
      else if (mode == "none") scene.seam_mode = SeamMode::none;
      else fail("seams", "is \"" + mode + "\"", "use \"auto\", \"none\", or a list of {\"name\", \"pieces\": [a, b]}");
    } else if (seams.is_array()) {
      scene.seam_mode = SeamMode::listed;
      for (size_t i = 0; i < seams.size(); ++i) {
        const std::string where = "seams[" + std::to_string(i) + "]";
        const auto& s = seams[i];
        if (!s.is_object()) fail(where, "is " + type_of(s) + ", not an object", "give {\"name\": ..., \"pieces\": [a, b]}");
        refuse_unknown(s, where, {"name", "pieces"});
        SeamSpec spec;
        spec.name = get_string(require(s, "name", where, "name the seam; the SVG labels sewn edges with it"), where + ".name");
        const auto& between = require(s, "pieces", where, "give the two pieces it sews, or one piece twice for a self-seam");
        if (!between.is_array() || between.size() != 2)
          fail(where + ".pieces", "must list exactly two piece names", "repeat a name for a self-seam");
        spec.piece_a = get_string(between[0], where + ".pieces[0]");
        spec.piece_b = get_string(between[1], where + ".pieces[1]");
        check_piece(spec.piece_a, where + ".pieces[0]");
        check_piece(spec.piece_b, where + ".pieces[1]");
        scene.seams.push_back(std::move(spec));
      }
    } else {
      fail("seams", "is " + type_of(seams), "use \"auto\", \"none\", or a list of {\"name\", \"pieces\": [a, b]}");
    }
  }

  if (j.contains("bands")) {
    const auto& bands = j["bands"];
    if (!bands.is_array())
      fail("bands", "must be a list", "give [{\"name\": \"waistband\", \"point\": [x, y, z]}], a point near each opening");
    for (size_t i = 0; i < bands.size(); ++i) {
      const std::string where = "bands[" + std::to_string(i) + "]";
      const auto& b = bands[i];
      if (!b.is_object()) fail(where, "is " + type_of(b) + ", not an object", "give {\"name\": ..., \"point\": [x, y, z]}");
      refuse_unknown(b, where, {"name", "point"});
      BandSpec spec;
      spec.name = get_string(require(b, "name", where, "name the band; the report lists it by name"), where + ".name");
      if (spec.name.empty()) fail(where + ".name", "is empty", "name the band, e.g. \"waistband\"");
      for (const auto& other : scene.bands)
        if (other.name == spec.name) fail(where + ".name", "\"" + spec.name + "\" is used by two bands", "give each band its own name");
      spec.point = get_point(require(b, "point", where, "give a point [x, y, z] on or near the opening, in the scene's units"),
                             where + ".point", scale);
      scene.bands.push_back(std::move(spec));
    }
  }

  if (j.contains("anchors")) {
    const auto& anchors = j["anchors"];
    if (!anchors.is_array()) fail("anchors", "must be a list", "give [{\"point\": [x, y, z], \"pressure\": 50, \"unit\": \"Pa\"}]");
    for (size_t i = 0; i < anchors.size(); ++i) {
      const std::string where = "anchors[" + std::to_string(i) + "]";
      const auto& a = anchors[i];
      if (!a.is_object()) fail(where, "is " + type_of(a) + ", not an object", "give {\"point\": [x, y, z], \"pressure\": 50}");
      refuse_unknown(a, where, {"point", "pressure", "strain", "unit", "piece"});
      AnchorSpec spec;
      spec.point = get_point(require(a, "point", where, "give the anchor's point [x, y, z] in the scene's units"), where + ".point", scale);
      const bool has_p = a.contains("pressure"), has_s = a.contains("strain");
      if (has_p == has_s)
        fail(where, has_p ? "gives both pressure and strain" : "gives neither pressure nor strain",
             "an anchor prescribes one of them");
      if (has_p) {
        spec.target = AnchorTarget::pressure;
        spec.value = get_pressure(a, where);
      } else {
        if (a.contains("unit")) fail(where + ".unit", "is given with a strain", "a strain has no unit; drop \"unit\"");
        spec.target = AnchorTarget::strain;
        spec.value = get_number(a["strain"], where + ".strain", 0.0, "strain (0.2 = 20% stretch)");
      }
      if (a.contains("piece")) {
        spec.piece = get_string(a["piece"], where + ".piece");
        check_piece(*spec.piece, where + ".piece");
      }
      scene.anchors.push_back(std::move(spec));
    }
  }

  if (j.contains("pressure_regions")) {
    const auto& regions = j["pressure_regions"];
    const char* example = "give [{\"name\": \"calf\", \"heights\": [from, to], \"pressure\": 20, \"unit\": \"mmHg\"}] "
                          "or [{\"name\": \"scar\", \"point\": [x, y, z], \"radius\": r, \"pressure\": 3000}]";
    if (!regions.is_array()) fail("pressure_regions", "must be a list", example);
    for (size_t i = 0; i < regions.size(); ++i) {
      const std::string where = "pressure_regions[" + std::to_string(i) + "]";
      const auto& r = regions[i];
      if (!r.is_object()) fail(where, "is " + type_of(r) + ", not an object", example);
      refuse_unknown(r, where, {"name", "heights", "point", "radius", "pressure", "unit", "evenness"});
      PressureRegion region;
      region.name = get_string(require(r, "name", where, "name the region, e.g. \"calf\": the report and warnings use it"),
                               where + ".name");
      if (region.name.empty()) fail(where + ".name", "is empty", "name the region, e.g. \"calf\"");
      for (const auto& other : scene.pressure_regions)
        if (other.name == region.name)
          fail(where + ".name", "\"" + region.name + "\" is used by two pressure regions", "give each region its own name");
      const bool band = r.contains("heights"), ball = r.contains("point") || r.contains("radius");
      if (band == ball)
        fail(where, band ? "gives both heights and a point or radius" : "gives neither heights nor a point and radius",
             "a region is a band between two heights along \"up\" ({\"heights\": [from, to]}) or a ball "
             "({\"point\": [x, y, z], \"radius\": r}), in the scene's units");
      if (band) {
        const auto& h = r["heights"];
        const char* hint = "give [from, to]: heights along the scene's \"up\" (the mesh coordinates' p . up), in the "
                           "scene's units, from below to above";
        if (!h.is_array() || h.size() != 2) fail(where + ".heights", "is " + h.dump() + ", not a pair [from, to]", hint);
        double v[2];
        for (int k = 0; k < 2; ++k) {
          const std::string key = where + ".heights[" + std::to_string(k) + "]";
          if (!h[k].is_number() || !std::isfinite(h[k].get<double>()))
            fail(key, "is " + h[k].dump() + ", not a finite number", hint);
          v[k] = h[k].get<double>() * scale;
        }
        if (!(v[0] < v[1])) fail(where + ".heights", "is " + h.dump() + ": from must be below to", hint);
        region.shape = RegionShape::band;
        region.up = scene.up;
        region.from = v[0];
        region.to = v[1];
      } else {
        region.shape = RegionShape::ball;
        region.center = get_point(require(r, "point", where, "give the ball's centre [x, y, z] in the scene's units"),
                                  where + ".point", scale);
        region.radius = get_number(require(r, "radius", where, "give the ball's radius in the scene's units"),
                                   where + ".radius", 0.0, "the scene's units") * scale;
        if (!(region.radius > 0)) fail(where + ".radius", "is 0", "give a radius > 0 in the scene's units");
      }
      require(r, "pressure", where, "give the mean pressure asked over the region, in Pa or with \"unit\": \"mmHg\"");
      region.value = get_pressure(r, where);
      if (r.contains("evenness"))
        region.evenness = get_number(r["evenness"], where + ".evenness", 0.0,
                                     "evenness (0: the mean only; 1: every vertex asked as much as the mean)");
      scene.pressure_regions.push_back(std::move(region));
    }
  }

  if (j.contains("material")) {
    const auto& m = j["material"];
    if (!m.is_object()) fail("material", "is " + type_of(m) + ", not an object", "give {\"pressure_model\": \"membrane\", \"stiffness\": 10.04}");
    refuse_unknown(m, "material", {"pressure_model", "stiffness", "s", "friction"});
    if (m.contains("pressure_model")) {
      const auto model = get_string(m["pressure_model"], "material.pressure_model");
      if (model == "membrane") scene.material.pressure_model = PressureModel::membrane;
      else if (model == "paper") scene.material.pressure_model = PressureModel::paper;
      else fail("material.pressure_model", "is \"" + model + "\"", "use \"membrane\" (Laplace's law) or \"paper\" (eq. 5)");
    }
    if (m.contains("stiffness")) {
      scene.material.stiffness = get_number(m["stiffness"], "material.stiffness", 0.0, "N/m");
      if (scene.material.stiffness <= 0) fail("material.stiffness", "must be positive", "membrane stiffness in N/m, e.g. 10.04");
    }
    if (m.contains("s")) {
      scene.material.s = get_number(m["s"], "material.s", 0.0, "the paper's units");
      if (scene.material.s <= 0) fail("material.s", "must be positive", "the paper calibrates s = 242.56");
    }
    if (m.contains("friction")) {
      if (!m["friction"].is_number())
        fail("material.friction", "is " + type_of(m["friction"]) + ", not a number",
             "give the friction coefficient, a ratio without unit, e.g. 0.4");
      scene.material.friction = m["friction"].get<double>();
      if (!(scene.material.friction >= 0 && scene.material.friction <= 5))
        fail("material.friction", "is " + format_number(scene.material.friction) + ", outside 0 to 5",
             "the fabric's friction coefficient on skin, which is mostly a few tenths (docs/solver.md, "
             "\"Friction\"); 0 for a frictionless balance");
      if (scene.material.friction > 0 && scene.material.pressure_model == PressureModel::paper)
        fail("material.friction", "needs the membrane pressure model",
             "under eq. 5 the balance rows are forces, not tractions, and cannot be compared with the pressure: "
             "drop friction or use \"pressure_model\": \"membrane\"");
    }
  }

  if (j.contains("baselines")) {
    const auto& b = j["baselines"];
    if (!b.is_array()) fail("baselines", "must be a list", "e.g. [\"lscm\", \"arap\", \"shrink\"]");
    for (const auto& item : b) {
      const auto name = get_string(item, "baselines");
      if (name != "lscm" && name != "arap" && name != "shrink")
        fail("baselines", "\"" + name + "\" is not a baseline", "choose from lscm, arap, shrink");
      if (std::find(scene.baselines.begin(), scene.baselines.end(), name) == scene.baselines.end()) scene.baselines.push_back(name);
    }
  }

  scene.output = (base_dir / (j.contains("output") ? get_string(j["output"], "output") : std::string("out"))).lexically_normal();

  const auto& structural = scene_structural_keys();
  for (const auto& [key, value] : j.items())
    if (std::find(structural.begin(), structural.end(), key) == structural.end()) scene.sections[key] = value;
  // seams.cut's nested keys have no OptionSpec types; checking them here lets `pattern
  // validate` reject a bad cut without running anything.
  if (scene.sections.contains("cut") && !scene.sections["cut"].is_boolean()) parse_cut_section(scene.sections["cut"], scene.units);
  return scene;
}

Scene load_scene(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw Error(ErrorCode::bad_scene, "cannot read the scene file " + file.string(), "check the path");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  json j;
  try {
    j = json::parse(text, nullptr, true, /*ignore_comments=*/true);
  } catch (const json::exception& e) {
    // Turn the byte offset into a line and column a person can find (parse errors carry it;
    // others, such as a number too large for a double, do not).
    const auto* parse_error = dynamic_cast<const json::parse_error*>(&e);
    const size_t byte = parse_error ? parse_error->byte : 0;
    size_t line = 1, column = 1;
    for (size_t i = 0; i + 1 < byte && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    std::string what = e.what();
    const auto bracket = what.find("] ");
    if (bracket != std::string::npos) what = what.substr(bracket + 2);  // drop "[json.exception...]"
    const auto colon = what.find(": ");  // after nlohmann's own "at line L, column C"
    if (parse_error && colon != std::string::npos) what = what.substr(colon + 2);
    const std::string where = parse_error ? ":" + std::to_string(line) + ":" + std::to_string(column) : "";
    throw Error(ErrorCode::bad_scene, file.string() + where + ": invalid JSON: " + what,
                "fix the JSON syntax (comments with // are allowed)");
  }
  const fs::path absolute = fs::absolute(file).lexically_normal();
  try {
    return parse_scene(j, absolute.parent_path(), absolute);
  } catch (const Error& e) {
    throw e.with_context(file.string());
  }
}

}  // namespace pattern
