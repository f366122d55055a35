// `pattern info MESH`: what a mesh file holds, as text or JSON. Exits 0 for a clean mesh,
// 2 (bad mesh) when it cannot be read or has problems validation would reject, printing the
// figures it could compute all the same.
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "commands.h"
#include "print_error.h"
#include "pattern/error.h"
#include "pattern/io/import_mesh.h"
#include "pattern/mesh/mesh_info.h"
#include "pattern/units.h"

namespace pattern::tool {
namespace {

struct InfoArgs {
  std::string mesh;
  bool json = false;
  std::string group;
  std::string unit = "mm";
  std::string reader = "auto";
  std::string weld = "auto";
};

std::string fmt(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

std::string vec(const Vec3& v) { return "(" + fmt(v.x()) + ", " + fmt(v.y()) + ", " + fmt(v.z()) + ")"; }

int run_info(const InfoArgs& args) {
  ImportOptions options;
  const auto unit = parse_length_unit(args.unit);
  if (!unit) throw Error(ErrorCode::bad_usage, "--unit " + args.unit + " is not a length unit", "use mm, cm, dm or m");
  options.scale = millimetres_per(*unit);
  if (!args.group.empty()) options.group = args.group;
  options.reader = args.reader == "assimp" ? ImportReader::assimp : ImportReader::automatic;
  options.weld = args.weld == "position" ? WeldPolicy::by_position
                 : args.weld == "indexed" ? WeldPolicy::as_indexed
                                          : WeldPolicy::automatic;
  const ImportResult imported = import_mesh(args.mesh, options);
  const MeshInfo info = mesh_info(imported.mesh);

  if (args.json) {
    nlohmann::json j = to_json(info);
    j["file"] = args.mesh;
    if (!args.group.empty()) j["group"] = args.group;
    j["unit"] = args.unit;
    j["import"] = {{"format", std::string(to_string(imported.format))},
                   {"reader", imported.reader},
                   {"welded_by_position", imported.welded_by_position},
                   {"file_vertices", imported.file_vertices},
                   {"welded_vertices", imported.welded_vertices},
                   {"file_polygons", imported.file_polygons},
                   {"triangulated_polygons", imported.triangulated_polygons},
                   {"dropped_primitives", imported.dropped_primitives},
                   {"unselected_vertices", imported.unselected_vertices},
                   {"groups", imported.groups}};
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << imported.source << " (" << to_string(imported.format) << ", read by " << imported.reader << ")\n";
    std::cout << "  vertices " << info.vertices << " (referenced " << info.referenced_vertices << "), faces " << info.faces
              << ", edges " << info.edges << "\n";
    std::cout << "  components " << info.components;
    if (info.boundary_loops) std::cout << ", boundary loops " << *info.boundary_loops;
    if (info.genus) std::cout << ", genus " << *info.genus;
    std::cout << (info.manifold ? ", manifold" : ", not manifold: " + info.not_manifold_because) << "\n";
    if (info.component_info.size() > 1) {
      std::cout << "  per component (V/F/loops/genus):";
      const size_t shown = std::min<size_t>(info.component_info.size(), 12);
      for (size_t c = 0; c < shown; ++c) {
        const ComponentInfo& ci = info.component_info[c];
        std::cout << " " << ci.vertices << "/" << ci.faces << "/" << ci.boundary_loops << "/" << ci.genus;
      }
      if (shown < info.component_info.size()) std::cout << " ...";
      std::cout << "\n";
    }
    if (info.box)
      std::cout << "  bounding box " << vec(info.box->min) << " to " << vec(info.box->max) << " mm, size "
                << vec(info.box->max - info.box->min) << " mm, area " << fmt(info.area) << " mm^2\n";
    if (info.edge_lengths.count)
      std::cout << "  edge length min " << fmt(info.edge_lengths.min) << ", mean " << fmt(info.edge_lengths.mean) << ", max "
                << fmt(info.edge_lengths.max) << ", stddev " << fmt(info.edge_lengths.stddev) << " mm\n";
    std::cout << "  import: " << imported.file_vertices << " vertices read, " << imported.welded_vertices
              << " welded by position, " << imported.triangulated_polygons << " polygons triangulated, "
              << imported.dropped_primitives << " points/lines dropped";
    if (imported.unselected_vertices) std::cout << ", " << imported.unselected_vertices << " vertices of other groups";
    std::cout << "\n";
    if (!imported.groups.empty()) {
      std::cout << "  groups (" << imported.groups.size() << "):";
      const size_t shown = std::min<size_t>(imported.groups.size(), 20);
      for (size_t i = 0; i < shown; ++i) std::cout << " " << imported.groups[i];
      if (shown < imported.groups.size()) std::cout << " ...";
      std::cout << "\n";
    }
    if (info.coincident_vertices) std::cout << "  " << info.coincident_vertices << " vertices coincide with another vertex\n";
    for (const MeshFinding& f : info.problems)
      std::cout << "  problem: " << to_string(f.problem) << " x" << f.count << ": " << f.message << "\n";
  }
  if (!info.problems.empty()) {
    const MeshFinding& f = info.problems.front();
    print_error(Error(ErrorCode::bad_mesh,
                      imported.source + ": " + f.message +
                          (info.problems.size() > 1 ? " (" + std::to_string(info.problems.size() - 1) + " more kinds of problem listed)" : ""),
                      "see the problems above; docs/import.md lists the repairs a scene can allow"));
    return pattern::exit_status(ErrorCode::bad_mesh);
  }
  return 0;
}

}  // namespace

void add_info_command(CLI::App& app) {
  auto args = std::make_shared<InfoArgs>();
  auto* cmd = app.add_subcommand("info", "describe a mesh file: counts, topology, size, edge lengths, problems");
  cmd->add_option("mesh", args->mesh, "the mesh file (" + supported_mesh_extensions() + ")")->required();
  cmd->add_flag("--json", args->json, "print the figures as JSON");
  cmd->add_option("--group", args->group, "only this OBJ group / object or assimp mesh/node name");
  cmd->add_option("--unit", args->unit, "the file's length unit, converted to mm")
      ->capture_default_str()
      ->check(CLI::IsMember({"mm", "cm", "dm", "m"}));
  cmd->add_option("--reader", args->reader, "auto: double-precision OBJ/OFF/PLY readers; assimp: assimp for all")
      ->check(CLI::IsMember({"auto", "assimp"}));
  cmd->add_option("--weld", args->weld, "auto, position (weld by exact position) or indexed (keep the file's indexing)")
      ->check(CLI::IsMember({"auto", "position", "indexed"}));
  cmd->callback([args] {
    try {
      exit_status = run_info(*args);
    } catch (const Error& e) {
      print_error(e);
      exit_status = pattern::exit_status(e.code());
    } catch (const std::exception& e) {
      std::cerr << "pattern info: internal error: " << e.what() << "\n";
      exit_status = 1;
    }
  });
}

}  // namespace pattern::tool
