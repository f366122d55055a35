// What the three baseline stages (baseline.lscm, baseline.arap, baseline.shrink) share: run
// only when the scene's "baselines" lists them, lay out every piece with one method, keep the
// layout in Piece::baselines, write DIR/baselines/<name>/<piece>/pattern.obj, and put what the
// layout gives when worn into the piece's report under ["baselines"][name].
#pragma once

#include <algorithm>
#include <functional>
#include <optional>
#include <vector>

#include "pattern/error.h"
#include "pattern/flatten/baseline.h"
#include "pattern/flatten/wear.h"
#include "pattern/io/export_mesh.h"
#include "pattern/io/export_report.h"
#include "stages/stages.h"

namespace pattern::stages {

class BaselineStage final : public Stage {
 public:
  // The scene for what a method takes from it (the shrink baseline's up).
  using Method = std::function<BaselineResult(const Piece&, const Options&, const Scene&)>;
  BaselineStage(StageInfo info, std::string method, Method run) : info_(std::move(info)), method_(std::move(method)), run_(std::move(run)) {}
  const StageInfo& info() const override { return info_; }

  std::optional<std::string> not_needed(const Scene& scene, const Options&) const override {
    if (std::find(scene.baselines.begin(), scene.baselines.end(), method_) != scene.baselines.end()) return std::nullopt;
    return "the scene's \"baselines\" does not list \"" + method_ + "\"";
  }

  void run(StageContext& ctx) const override {
    const int np = static_cast<int>(ctx.garment.pieces.size());
    std::vector<std::optional<BaselineResult>> results(np);
    for (int p = 0; p < np; ++p) {
      const Piece& piece = ctx.garment.pieces[p];
      nlohmann::json& entry = ctx.piece_report(piece.name)["baselines"][method_];
      BaselineResult result;
      try {
        result = run_(piece, ctx.options, ctx.scene);
      } catch (const Error& e) {
        // A piece the method cannot take (not a disk, ...) is reported, and the run goes on:
        // the comparison is a figure, not the product.
        if (e.code() != ErrorCode::bad_mesh) throw e.with_context(piece.name);
        ctx.warn(piece.name + ": " + method_ + " not computed: " + e.message() + " (" + e.hint() + ")");
        entry = {{"skipped", e.message()}, {"hint", e.hint()}};
        continue;
      }
      bool finite = result.positions.size() == piece.mesh.positions.size();
      for (const auto& q : result.positions) finite = finite && q.allFinite();
      if (!finite) {  // never write "nan" into a file
        ctx.warn(piece.name + ": " + method_ + " gave non-finite positions; not written");
        entry = {{"skipped", method_ + " gave non-finite positions"}, {"hint", "remesh the piece (mesh.remesh)"}};
        continue;
      }
      results[p] = std::move(result);
    }

    // Worn all at once: an anchor on a seam feels the bars of every piece sewn there.
    std::vector<const std::vector<Vec2>*> layouts(np, nullptr);
    for (int p = 0; p < np; ++p)
      if (results[p]) layouts[p] = &results[p]->positions;
    const auto wear = garment_wear_figures(ctx.garment, layouts);
    int done = 0;
    for (int p = 0; p < np; ++p) {
      if (!results[p]) continue;
      Piece& piece = ctx.garment.pieces[p];
      BaselineResult& result = *results[p];
      nlohmann::json& entry = ctx.piece_report(piece.name)["baselines"][method_];
      entry = to_json(*wear[p], result.seconds);
      entry["scale"] = result.scale;
      if (result.iterations > 0) entry["iterations"] = result.iterations;
      const std::string file = "baselines/" + method_ + "/" + piece.name + "/pattern.obj";
      write_text_file(ctx.output.file(file),
                      pattern_obj(piece.mesh, result.positions, "baseline " + method_ + " of piece " + piece.name));
      entry["file"] = file;
      if (!wear[p]->validity.valid())
        ctx.warn(piece.name + ": the " + method_ + " pattern is not valid (" + std::to_string(wear[p]->validity.flipped_triangles) +
                 " flipped triangles, " + std::to_string(wear[p]->validity.boundary_crossings) + " boundary crossings)");
      BaselineLayout layout{method_, std::move(result.positions), result.seconds};
      auto it = std::find_if(piece.baselines.begin(), piece.baselines.end(),
                             [&](const BaselineLayout& b) { return b.name == method_; });
      if (it != piece.baselines.end()) *it = std::move(layout);
      else piece.baselines.push_back(std::move(layout));
      ++done;
    }
    ctx.record.figures["pieces"] = done;
  }

 private:
  StageInfo info_;
  std::string method_;
  Method run_;
};

inline StageInfo baseline_info(std::string name, std::string summary, std::string section) {
  StageInfo info;
  info.name = std::move(name);
  info.summary = std::move(summary);
  info.section = std::move(section);
  info.needs = {std::string(facts::valid_mesh)};
  info.provides = {std::string(facts::baselines)};
  return info;
}

}  // namespace pattern::stages
