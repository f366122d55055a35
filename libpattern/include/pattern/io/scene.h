// Scenes: a JSON file that says which meshes, which seams, anchors, material and stage options.
// The format is documented in docs/scene.md.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pattern/garment.h"
#include "pattern/mesh/cut.h"
#include "pattern/units.h"

namespace pattern {

struct PieceSpec {
  std::string name;
  std::filesystem::path mesh;        // absolute, resolved against the scene's folder
  std::optional<std::string> group;  // OBJ group / assimp mesh name to select
  std::vector<std::string> repair;   // repairs the user allows, see docs/scene.md
};

struct AnchorSpec {
  Vec3 point = Vec3::Zero();  // mm
  AnchorTarget target = AnchorTarget::pressure;
  double value = 0.0;                // Pa, or strain
  std::optional<std::string> piece;  // restrict the nearest-vertex search to one piece
};

enum class SeamMode { none, automatic, listed };

struct SeamSpec {
  std::string name;
  std::string piece_a, piece_b;  // equal for a self-seam
};

// A free opening declared sewn to an elastic band: the opening whose boundary passes nearest
// `point` (a cuff, a waist) is sewn, so its bars stay unstretched like any sewn edge.
struct BandSpec {
  std::string name;
  Vec3 point = Vec3::Zero();  // mm; on, near or in the middle of the opening
};

struct Scene {
  int version = 1;
  std::filesystem::path file;  // the scene file itself; empty for an in-memory scene
  std::filesystem::path base_dir;
  LengthUnit units = LengthUnit::mm;
  // Up on the body, in the mesh files' axes (unit length): patterns are laid out with it up on
  // the sheet. +z unless the scene says otherwise ("up": "+y" for MakeHuman's Y-up meshes).
  Vec3 up = Vec3::UnitZ();
  std::vector<PieceSpec> pieces;
  SeamMode seam_mode = SeamMode::none;
  std::vector<SeamSpec> seams;  // when seam_mode == listed
  std::vector<BandSpec> bands;  // free openings sewn to elastic bands, by seams.tag
  std::vector<AnchorSpec> anchors;
  // Mean pressures asked over a band or a ball, in mm and Pa; a band's `up` is the scene's.
  std::vector<PressureRegion> pressure_regions;
  Material material;
  std::vector<std::string> baselines;  // "lscm", "arap", "shrink"
  std::filesystem::path output;        // absolute
  // The stages' own option sections, by scene key ("solver", "remesh", "flatten", "export",
  // ...), checked against the owning stage's OptionSpecs by the pipeline. A section given as
  // `false` disables its stage.
  nlohmann::json sections = nlohmann::json::object();
};

// Keys the scene format owns itself; any other top-level key must be a stage's section.
const std::vector<std::string>& scene_structural_keys();

// Parses a scene. Throws Error(bad_scene) naming the key, what is wrong and what is allowed.
// `base_dir` resolves relative paths. Stage sections are kept raw; see validate_scene().
Scene parse_scene(const nlohmann::json& json, const std::filesystem::path& base_dir,
                  const std::filesystem::path& file = {});

// Parses the `cut` section (seams.cut's options, docs/remesh_and_cut.md): region planes and seed,
// seam curves, piece names, and the simple options when given. Points are in `units`, converted
// to mm. Unknown keys anywhere are Error(bad_scene) naming "cut.<key>" and listing the allowed
// keys. parse_scene() calls it, so `pattern validate` checks the nested keys too.
CutOptions parse_cut_section(const nlohmann::json& section, LengthUnit units);

// Reads and parses a scene file. Throws Error(bad_scene) with the file, line and column on
// malformed JSON, Error(io_failed) when the file cannot be read.
Scene load_scene(const std::filesystem::path& file);

}  // namespace pattern
