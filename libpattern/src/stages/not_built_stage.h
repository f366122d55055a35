// A stage whose interface is registered but whose algorithm has not landed yet. It never fakes
// a result: running it fails with Error(not_built_yet).
#pragma once

#include "pattern/error.h"
#include "pattern/stage.h"

namespace pattern::stages {

class NotBuiltStage final : public Stage {
 public:
  NotBuiltStage(StageInfo info, std::string issue) : info_(std::move(info)), issue_(std::move(issue)) {}
  const StageInfo& info() const override { return info_; }
  void run(StageContext&) const override {
    throw Error(ErrorCode::not_built_yet, info_.name + " is not built yet (" + issue_ + ")",
                "skip it with --skip " + info_.name + ", or use a build that includes it");
  }

 private:
  StageInfo info_;
  std::string issue_;
};

}  // namespace pattern::stages
