#include "pattern/pipeline/registry.h"

#include "pattern/error.h"
#include "stages/stages.h"

namespace pattern {

void Registry::add(std::unique_ptr<Stage> stage) {
  if (find(stage->info().name))
    throw Error(ErrorCode::internal, "stage " + stage->info().name + " is registered twice");
  stages_.push_back(std::move(stage));
}

const Stage* Registry::find(std::string_view name) const {
  for (const auto& s : stages_)
    if (s->info().name == name) return s.get();
  return nullptr;
}

const Stage* Registry::owner_of_section(std::string_view key) const {
  for (const auto& s : stages_)
    if (!s->info().section.empty() && s->info().section == key) return s.get();
  return nullptr;
}

void register_builtin_stages(Registry& registry) {
  registry.add(stages::make_io_import_stage());
  registry.add(stages::make_mesh_validate_stage());
  registry.add(stages::make_seams_cut_stage());
  registry.add(stages::make_mesh_remesh_stage());
  registry.add(stages::make_seams_tag_stage());
  registry.add(stages::make_anchors_place_stage());
  registry.add(stages::make_solve_relax_stage());
  registry.add(stages::make_flatten_lengths_stage());
  registry.add(stages::make_baseline_lscm_stage());
  registry.add(stages::make_baseline_arap_stage());
  registry.add(stages::make_baseline_shrink_stage());
  registry.add(stages::make_io_export_stage());
}

const Registry& builtin_registry() {
  static const Registry registry = [] {
    Registry r;
    register_builtin_stages(r);
    return r;
  }();
  return registry;
}

}  // namespace pattern
