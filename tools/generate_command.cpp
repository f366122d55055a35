// `pattern generate SHAPE -o FILE.obj`: meshes with known answers (cylinders, cones, caps,
// disks, saddles) at a given edge length.
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.h"
#include "pattern/error.h"
#include "pattern/io/obj_text.h"
#include "pattern/io/output_dir.h"
#include "pattern/mesh/generate.h"

namespace pattern::tool {
namespace {

namespace fs = std::filesystem;

struct GenerateArgs {
  std::string shape;
  std::string output;
  double radius = 50, height = 100, edge_length = 8, top_radius = 35, size = 100, curvature = 0.01;
  bool uniform_diagonals = false;
};

// Written beside the target and renamed, so a failed write leaves no half file.
void write_atomically(const fs::path& path, const std::string& text) {
  const fs::path temporary = path.string() + ".tmp";
  write_text_file(temporary, text);
  fs::rename(temporary, path);
}

}  // namespace

void add_generate_command(CLI::App& app) {
  auto args = std::make_shared<GenerateArgs>();
  auto* cmd = app.add_subcommand("generate", "write a mesh with a known answer (lengths in mm)");
  cmd->add_option("shape", args->shape, "cylinder-tube | cylinder-cut | cylinder-halves | cone | cone-cut | cap | disk | saddle")
      ->required()
      ->check(CLI::IsMember({"cylinder-tube", "cylinder-cut", "cylinder-halves", "cone", "cone-cut", "cap", "disk", "saddle"}));
  cmd->add_option("-o,--output", args->output, "OBJ file to write; cylinder-halves writes <stem>_front.obj and <stem>_back.obj")
      ->required();
  cmd->add_option("--radius", args->radius, "radius (cylinder, cap, disk; bottom radius of a cone), mm")->check(CLI::PositiveNumber);
  cmd->add_option("--height", args->height, "height (cylinder, cone), mm")->check(CLI::PositiveNumber);
  cmd->add_option("--edge-length", args->edge_length, "target edge length, mm")->check(CLI::PositiveNumber);
  cmd->add_option("--top-radius", args->top_radius, "top radius of a cone, mm")->check(CLI::PositiveNumber);
  cmd->add_option("--size", args->size, "side of a saddle's square footprint, mm")->check(CLI::PositiveNumber);
  cmd->add_option("--curvature", args->curvature, "saddle curvature k in z = k (x^2 - y^2) / 2, 1/mm");
  cmd->add_flag("--uniform-diagonals", args->uniform_diagonals, "split every cylinder quad the same way (default: alternating)");
  cmd->callback([args] {
    const fs::path out = fs::absolute(args->output);
    if (!out.parent_path().empty()) fs::create_directories(out.parent_path());
    const CylinderSpec cylinder{.radius = args->radius, .height = args->height, .edge_length = args->edge_length,
                                .alternate_diagonals = !args->uniform_diagonals};
    const std::string what = "pattern generate " + args->shape;
    auto emit = [&](const fs::path& path, const TriangleMesh& mesh) {
      write_atomically(path, obj_text(mesh, what + " (mm)"));
      std::cout << path.string() << ": " << mesh.vertex_count() << " vertices, " << mesh.face_count() << " faces\n";
    };
    const std::string& s = args->shape;
    if (s == "cylinder-halves") {
      const auto shells = make_cylinder_half_shells(cylinder);
      const fs::path stem = out.parent_path() / out.stem();
      emit(stem.string() + "_front.obj", shells[0]);
      emit(stem.string() + "_back.obj", shells[1]);
    } else if (s == "cylinder-tube") {
      emit(out, make_cylinder_tube(cylinder));
    } else if (s == "cylinder-cut") {
      emit(out, make_cylinder_cut_open(cylinder));
    } else if (s == "cone" || s == "cone-cut") {
      emit(out, make_truncated_cone({.bottom_radius = args->radius, .top_radius = args->top_radius, .height = args->height,
                                     .edge_length = args->edge_length, .cut_open = s == "cone-cut"}));
    } else if (s == "cap") {
      emit(out, make_hemisphere_cap({.radius = args->radius, .edge_length = args->edge_length}));
    } else if (s == "disk") {
      emit(out, make_flat_disk({.radius = args->radius, .edge_length = args->edge_length}));
    } else {
      emit(out, make_saddle({.size = args->size, .curvature = args->curvature, .edge_length = args->edge_length}));
    }
    exit_status = 0;
  });
}

}  // namespace pattern::tool
