// Factories of the built-in stages, one per file in this folder, registered in
// pipeline/registry.cpp in execution order.
#pragma once

#include <memory>

#include "pattern/stage.h"

namespace pattern::stages {

std::unique_ptr<Stage> make_io_import_stage();
std::unique_ptr<Stage> make_mesh_validate_stage();
std::unique_ptr<Stage> make_seams_cut_stage();
std::unique_ptr<Stage> make_mesh_remesh_stage();
std::unique_ptr<Stage> make_seams_tag_stage();
std::unique_ptr<Stage> make_anchors_place_stage();
std::unique_ptr<Stage> make_solve_relax_stage();
std::unique_ptr<Stage> make_flatten_lengths_stage();
std::unique_ptr<Stage> make_baseline_lscm_stage();
std::unique_ptr<Stage> make_baseline_arap_stage();
std::unique_ptr<Stage> make_baseline_shrink_stage();
std::unique_ptr<Stage> make_io_export_stage();

}  // namespace pattern::stages
