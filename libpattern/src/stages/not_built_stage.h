// A stage whose interface is registered but whose algorithm has not landed yet. It never fakes
// a result: running it fails with Error(not_built_yet).
#pragma once

#include "pattern/error.h"
#include "pattern/stage.h"

namespace pattern::stages {

class NotBuiltStage final : public Stage {
 public:
  // `only_with_section`: the scene asks for this stage by having its section (e.g. "remesh").
  NotBuiltStage(StageInfo info, std::string issue, bool only_with_section = false)
      : info_(std::move(info)), issue_(std::move(issue)), only_with_section_(only_with_section) {}
  const StageInfo& info() const override { return info_; }
  std::optional<std::string> not_needed(const Scene& scene, const Options&) const override {
    if (only_with_section_ && !scene.sections.contains(info_.section))
      return "the scene has no \"" + info_.section + "\" section";
    return std::nullopt;
  }
  void run(StageContext&) const override {
    throw Error(ErrorCode::not_built_yet, info_.name + " is not built yet (" + issue_ + ")",
                "skip it with --skip " + info_.name + ", or use a build that includes it");
  }

 private:
  StageInfo info_;
  std::string issue_;
  bool only_with_section_;
};

}  // namespace pattern::stages
