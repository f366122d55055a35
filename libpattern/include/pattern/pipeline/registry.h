// The stages the tool knows, in the order a run executes them. Registration is explicit, in
// one function: static self-registration gets dropped by the linker from static libraries.
#pragma once

#include <memory>
#include <string_view>
#include <vector>

#include "pattern/stage.h"

namespace pattern {

class Registry {
 public:
  void add(std::unique_ptr<Stage> stage);  // throws Error(internal) on a duplicate name
  const Stage* find(std::string_view name) const;
  const std::vector<std::unique_ptr<Stage>>& stages() const { return stages_; }
  // The stage whose section is `key`, or null.
  const Stage* owner_of_section(std::string_view key) const;

 private:
  std::vector<std::unique_ptr<Stage>> stages_;
};

// Adds every built-in stage in execution order:
// io.import, mesh.validate, seams.cut, mesh.remesh, seams.tag, solve.relax, flatten.lengths,
// baseline.lscm, baseline.arap, baseline.shrink, io.export.
void register_builtin_stages(Registry& registry);

// A registry holding the built-in stages.
const Registry& builtin_registry();

}  // namespace pattern
