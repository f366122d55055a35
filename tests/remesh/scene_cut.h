// The cut scenes of meshes/scenes/ (knee sleeve, two-piece forearm, tights) as the tests read
// them: acceptance_test.cpp drives the library functions with their cut, scenes_test.cpp drives
// the stages with the whole scene. The seam points live in the scene files only.
#pragma once

#include <filesystem>
#include <string>

#include "pattern/io/import_mesh.h"
#include "pattern/io/scene.h"
#include "pattern/mesh/cut.h"
#include "support/run_tool.h"

namespace pattern::testing {

inline std::filesystem::path cut_scene_path(const std::string& name) {
  return source_dir() / "meshes" / "scenes" / (name + ".json");
}

struct SceneCut {
  Scene scene;
  TriangleMesh mesh;  // every piece of the scene as io.import reads it, side by side, in mm
  std::string what;   // the sources, for messages
  CutOptions options;
};

// Reads the scene and imports its pieces with its units and groups, as io.import and seams.cut
// do (without mesh.validate's repairs, which these scenes do not ask for).
inline SceneCut load_scene_cut(const std::string& name) {
  SceneCut out;
  out.scene = load_scene(cut_scene_path(name));
  for (const PieceSpec& spec : out.scene.pieces) {
    const ImportResult imported =
        import_mesh(spec.mesh, {.scale = millimetres_per(out.scene.units), .group = spec.group});
    const int offset = out.mesh.vertex_count();
    out.mesh.positions.insert(out.mesh.positions.end(), imported.mesh.positions.begin(), imported.mesh.positions.end());
    for (const auto& t : imported.mesh.triangles) out.mesh.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
    out.what += (out.what.empty() ? "" : " + ") + imported.source;
  }
  out.options = parse_cut_section(out.scene.sections.value("cut", nlohmann::json()), out.scene.units);
  return out;
}

}  // namespace pattern::testing
