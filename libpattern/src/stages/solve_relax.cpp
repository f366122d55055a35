// Stage solve.relax: the relaxed-length solver (issue 6), a thin adapter over relax_lengths().
#include <filesystem>
#include <optional>

#include "pattern/error.h"
#include "pattern/format.h"
#include "pattern/io/import_edges_csv.h"
#include "pattern/solve/relax.h"
#include "stages/stages.h"

namespace pattern::stages {
namespace {

nlohmann::json optional_number(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); }

// How the solve went, the same in the stage's figures and in every piece's report.
nlohmann::json solve_outcome(const RelaxResult& r) {
  return {
      {"mode", std::string(to_string(r.mode))},
      {"pressure_model", std::string(to_string(r.pressure_model))},
      {"iterations", r.iterations},
      {"converged", r.converged},
      {"stalled", r.stalled},
      {"time_limited", r.time_limited},
      {"projected_flat", r.projected_flat},
      {"restored_flat", r.restored_flat},
      {"interior_point_from", r.interior_point_from},
      {"final_delta_norm2", r.final_delta_norm2},
      {"final_residual_norm2", r.final_residual_norm2},
      {"seconds", r.seconds},
  };
}

class SolveRelaxStage final : public Stage {
 public:
  SolveRelaxStage() {
    info_.name = "solve.relax";
    info_.summary = "compute relaxed bar lengths giving the prescribed pressures and strains (truss-bar model)";
    info_.section = "solver";
    info_.needs = {std::string(facts::valid_mesh), std::string(facts::edge_kinds), std::string(facts::anchors)};
    info_.costly = true;
    info_.provides = {std::string(facts::rest_lengths)};
    info_.options = {
        {"mode", OptionType::choice, "default", std::nullopt, std::nullopt, {"default", "paper"}, "",
         "'paper': the paper as written (eq. 5 pressure, weighted least squares, x <- x + delta); 'default': "
         "membrane pressure (Laplace's law), exactly flat relaxed lengths, Levenberg-Marquardt convergence"},
        {"max_iterations", OptionType::integer, 500, 1.0, 1e6, {}, "", "iterations before giving up"},
        {"bounds", OptionType::choice, "active_set", std::nullopt, std::nullopt, {"active_set", "interior_point"}, "",
         "default mode: keep eps >= 0 by an active set (falling back to the interior-point method where it breaks "
         "down or stalls), or by the interior-point method from the start (for mostly slack garments)"},
        {"multipliers", OptionType::choice, "conjugate_gradients", std::nullopt, std::nullopt,
         {"conjugate_gradients", "minres"}, "",
         "default mode: how each step's multipliers are solved; 'minres' ends inconsistent systems at a "
         "least-squares solution (the tights scene in 105 iterations against 158), but 448 of 480 sewn "
         "saddles converge against 450 (docs/solver.md item 27)"},
        {"tolerance", OptionType::number, nullptr, 0.0, 1.0, {}, "",
         "stop when ||delta||^2 is below this; unset: 1e-5 in paper mode (the paper's), 1e-12 in default mode"},
        {"developability_weight", OptionType::number, 5.0, 0.0, 1e6, {}, "",
         "paper mode: weight of the developability rows (eq. 15); the paper uses 5"},
        {"initial_strain", OptionType::number, nullptr, 1e-12, 10.0, {}, "",
         "paper mode: start every non-sewn bar at this strain; unset: the uniform strain that meets the anchors, "
         "or 0.05 without anchors"},
        {"backend", OptionType::choice, "auto", std::nullopt, std::nullopt, {"auto", "cholmod", "eigen"}, "",
         "sparse Cholesky: CHOLMOD with Eigen's SimplicialLDLT as fallback, or one of them only"},
        {"damping_floor", OptionType::number, 1e-7, 1e-14, 1.0, {}, "",
         "default mode: smallest Levenberg-Marquardt damping, relative to the mean diagonal of the normal matrix; it "
         "holds the directions no row determines (where the optimum meets every row, 1e-3 of it until the "
         "objective stops falling)"},
        {"smoothing", OptionType::number, 0.1, 0.0, 1e3, {}, "",
         "default mode: weight of the rows asking neighbouring vertices for the same pressure, relative to "
         "equilibrium; it picks the most even pressure where balance and flatness leave the strain open (0: off)"},
        {"rest_metric_smoothing", OptionType::number, nullptr, 0.0, 1e3, {}, "",
         "default mode: weight of the rows asking each two triangles that share a bar for the same rest metric; "
         "bars of membrane width 0 carry no force, and these rows pick the least sheared rest shape where balance "
         "and pressure leave it open (zero under a uniform scaling or a cylinder stretched evenly around); unset: " +
             format_number(rest_metric_smoothing_with_friction) + " where material.friction is set, 0 otherwise"},
        {"friction_weight", OptionType::number, 1.0, 1e-6, 1e6, {}, "",
         "default mode, where material.friction is set: weight of the friction cones' rows (each vertex's tangential "
         "traction beyond friction x pressure), relative to the frictionless balance's 1"},
        {"friction_margin", OptionType::number, 0.1, 0.0, 1e3, {}, "",
         "default mode, where material.friction is set: weight of the frictionless balance kept beside the cones; "
         "it prefers smaller tractions inside them, a margin against slipping (0: the cones alone)"},
        {"flatness_tolerance", OptionType::number, 1e-11, 1e-15, 1.0, {}, "rad",
         "default mode: largest angle defect at which the relaxed lengths count as flat"},
        {"max_seconds", OptionType::number, nullptr, 1e-3, 1e7, {}, "s",
         "stop iterating after this much wall time (the result then depends on the machine's speed); unset: no limit"},
        {"warm_start", OptionType::boolean, true, {}, {}, {}, "",
         "default mode, on a run's second pass (after flatten.lengths split a piece): start from the first solve's "
         "strains, which the split's parts carry over, instead of the uniform start (false: start afresh)"},
        {"start_from", OptionType::string, nullptr, {}, {}, {}, "",
         "default mode: start from the strains an earlier run wrote (the output folder's <piece>/edges.csv; relative "
         "to the scene's folder), for each piece whose mesh is the one that run solved (the others start uniform, "
         "with a warning): a scene changed a little (pressures, anchors, material) then solves in fewer iterations"},
    };
  }
  const StageInfo& info() const override { return info_; }

  void run(StageContext& ctx) const override {
    const Options& o = ctx.options;
    RelaxOptions ro;
    ro.mode = o.string("mode") == "paper" ? RelaxMode::paper : RelaxMode::standard;
    ro.max_iterations = o.integer("max_iterations");
    ro.bounds = o.string("bounds") == "interior_point" ? BoundMethod::interior_point : BoundMethod::active_set;
    ro.multipliers =
        o.string("multipliers") == "minres" ? MultiplierSolve::minres : MultiplierSolve::conjugate_gradients;
    if (o.has("tolerance")) ro.tolerance = o.number("tolerance");
    ro.developability_weight = o.number("developability_weight");
    if (o.has("initial_strain")) ro.initial_strain = o.number("initial_strain");
    const std::string& backend = o.string("backend");
    ro.backend = backend == "cholmod" ? CholeskyBackend::cholmod
                 : backend == "eigen" ? CholeskyBackend::eigen
                                      : CholeskyBackend::automatic;
    ro.regularization = o.number("damping_floor");
    ro.flatness_tolerance = o.number("flatness_tolerance");
    ro.smoothing = o.number("smoothing");
    if (o.has("rest_metric_smoothing")) ro.rest_metric_smoothing = o.number("rest_metric_smoothing");
    ro.friction_weight = o.number("friction_weight");
    ro.friction_margin = o.number("friction_margin");
    if (o.has("max_seconds")) ro.max_seconds = o.number("max_seconds");
    // A second pass solves the garment the first one solved, but for the new seams of a split:
    // it starts at the first optimum, the split's parts carrying its strains (split_piece.h).
    if (ctx.pass > 1 && o.boolean("warm_start") && ro.mode == RelaxMode::standard) ro.start = RelaxStart::piece_strains;
    std::optional<int> pieces_from_files;
    if (ctx.pass == 1 && o.has("start_from")) {
      if (ro.mode == RelaxMode::paper) {
        ctx.warn("paper mode starts from initial_strain, as the paper does: start_from is ignored");
      } else {
        pieces_from_files = read_start_strains(ctx, o.string("start_from"));
        ro.start = RelaxStart::piece_strains;
      }
    }
    if (ctx.progress) ctx.progress(info_.name, 0.0, "solving " + std::string(to_string(ro.mode)) + " mode");
    const RelaxResult r = relax_lengths(ctx.garment, ro);
    // Paper mode solves under eq. 5 whatever the material says; the patterns are then checked
    // (io.export, the baselines) under the model the solve met, and the run says so.
    if (ctx.garment.material.pressure_model != r.pressure_model)
      ctx.warn("paper mode takes the pressure from the paper's eq. 5, not from material.pressure_model '" +
               std::string(to_string(ctx.garment.material.pressure_model)) +
               "': the patterns are checked under eq. 5 too (set \"pressure_model\": \"paper\" to say so)");
    ctx.garment.material.pressure_model = r.pressure_model;

    for (size_t p = 0; p < r.pieces.size(); ++p) {
      Piece& piece = ctx.garment.pieces[p];
      const PieceRelaxResult& pr = r.pieces[p];
      piece.rest_lengths = pr.rest_lengths;
      piece.strains = pr.strains;
      const RelaxMetrics& m = pr.metrics;
      nlohmann::json anchors = nlohmann::json::array();
      for (const AnchorResult& a : pr.anchors)
        anchors.push_back({{"index", a.index},
                           {"vertex", a.vertex},
                           {"target", a.target == AnchorTarget::pressure ? "pressure" : "strain"},
                           {"asked", a.value},
                           {"achieved", optional_number(a.achieved)}});
      nlohmann::json solve = solve_outcome(r);
      solve.update({
          {"E_P", optional_number(m.E_P)},
          {"E_P_relative", optional_number(m.E_P_relative)},
          {"E_F", m.E_F},
          {"E_F_relative", m.E_F_relative},
          {"equilibrium_nodes", m.equilibrium_nodes},
          // Eq. 22 as a mean over nodes, like eqs. 21, 23 and 25: a size-free form, the one
          // Table 1 is reported in (docs/solver.md, "Eq. 22 read as a mean").
          {"E_F_per_node", m.equilibrium_nodes > 0 ? m.E_F / m.equilibrium_nodes : 0.0},
          {"equilibrium_rms", m.equilibrium_rms},
          {"E_theta_mean", m.E_theta_mean},
          {"E_theta_max", m.E_theta_max},
          {"strain_min", m.strain_min},
          {"strain_mean", m.strain_mean},
          {"strain_max", m.strain_max},
          {"bars", m.bars},
          {"bars_at_zero", m.bars_at_zero},
          {"interior_vertices", m.interior_vertices},
          {"area_stretch_bound", optional_number(m.area_stretch_bound)},
          {"anchors", anchors},
      });
      ctx.piece_report(piece.name)["solve"] = std::move(solve);
    }
    ctx.report.solver_backend = r.backend;
    // One series per figure of RelaxIteration, an entry per iteration.
    const auto series = [&](auto member) {
      nlohmann::json values = nlohmann::json::array();
      for (const RelaxIteration& it : r.history) values.push_back(it.*member);
      return values;
    };
    nlohmann::json history = {
        {"delta_norm2", series(&RelaxIteration::delta_norm2)},
        {"residual_norm2", series(&RelaxIteration::residual_norm2)},
        {"max_angle_defect", series(&RelaxIteration::max_angle_defect)},
        // -1 where not computed (paper mode, penalty phase)
        {"stationarity", series(&RelaxIteration::stationarity)},
        {"barrier", series(&RelaxIteration::barrier)},
        {"qp_solves", series(&RelaxIteration::qp_solves)},
        {"blocked", series(&RelaxIteration::blocked)},
        {"damping", series(&RelaxIteration::step)},
        {"step_length", series(&RelaxIteration::step_length)},
        {"bars_at_zero", series(&RelaxIteration::bars_at_zero)},
        {"working_rows", series(&RelaxIteration::working_rows)},
        {"corrections", series(&RelaxIteration::corrections)},
        {"damping_raises", series(&RelaxIteration::damping_raises)},
        {"rows_joined", series(&RelaxIteration::rows_joined)},
        {"curvature_kept", series(&RelaxIteration::curvature_kept)},
        {"curvature_cuts", series(&RelaxIteration::curvature_cuts)},
        {"rows_dropped", series(&RelaxIteration::rows_dropped)},
    };
    nlohmann::json diagnoses = nlohmann::json::array();
    for (const RelaxDiagnosis& d : r.diagnoses) {
      std::string piece = d.piece >= 0 ? ctx.garment.pieces[d.piece].name : std::string();
      diagnoses.push_back({{"kind", d.kind}, {"piece", piece}, {"vertex", d.vertex}, {"anchor", d.anchor}, {"message", d.message}});
      if (d.region >= 0) diagnoses.back()["region"] = ctx.garment.pressure_regions[d.region].name;
      ctx.warn(d.message);
    }
    ctx.record.figures = solve_outcome(r);
    ctx.record.figures.update({
        {"friction", r.friction},
        {"rest_metric_smoothing", r.rest_metric_smoothing},
        {"backend", r.backend},
        {"multipliers", std::string(to_string(ro.multipliers))},
        {"equilibrium_nodes", r.equilibrium_nodes},
        // Over the whole garment, each sewn node once (the pieces' figures count a seam node in
        // each of its pieces).
        {"E_F", r.E_F},
        {"E_F_per_node", r.equilibrium_nodes > 0 ? r.E_F / r.equilibrium_nodes : 0.0},
        {"tolerance", r.tolerance},
        {"initial_strain", r.initial_strain},
        // What the solve that gave the result started from (paper mode: its initial_strain).
        {"start", r.mode == RelaxMode::paper        ? nlohmann::json(nullptr)
                  : r.bars_started_from_strains > 0 ? nlohmann::json("piece_strains")
                                                    : nlohmann::json("uniform")},
        {"bars_started_from_strains", r.bars_started_from_strains},
        {"pieces_started_from_files", pieces_from_files ? nlohmann::json(*pieces_from_files) : nlohmann::json(nullptr)},
        {"history", history},
        {"diagnoses", diagnoses},
    });
    if (!r.regions.empty()) {
      nlohmann::json regions = nlohmann::json::array();
      for (const RegionResult& rr : r.regions)
        regions.push_back({{"name", rr.name},
                           {"asked_pa", rr.value},
                           {"achieved_pa", optional_number(rr.achieved)},
                           {"nodes", rr.nodes},
                           {"undefined_nodes", rr.undefined_nodes},
                           {"area_mm2", rr.area}});
      ctx.record.figures["pressure_regions"] = regions;
    }
    for (const std::string& w : r.warnings) ctx.warn(w);
    if (r.stalled)
      ctx.warn("solve.relax stalled after " + std::to_string(r.iterations) +
               " iterations: the relaxed lengths are flat but the iteration stopped moving before it reached "
               "first-order optimality (stationarity " + format_number(r.history.back().stationarity) +
               "); the result is the best tensile compromise it found");
    else if (!r.converged)
      ctx.warn("solve.relax did not converge in " + std::to_string(r.iterations) + " iterations" +
               (r.time_limited ? std::string(", stopped by max_seconds") : std::string()) + " (||delta||^2 = " +
               format_number(r.final_delta_norm2) + ", tolerance " + format_number(r.tolerance) +
               "); the result is the last iterate");
    if (ctx.progress) ctx.progress(info_.name, 1.0, "done");
  }

 private:
  // Each piece's strains from `folder`/<piece>/edges.csv where its edges are the piece's, and
  // none otherwise (with a warning): a start from another mesh's strains would pair them with
  // the wrong bars. Returns how many pieces got them.
  static int read_start_strains(StageContext& ctx, const std::string& folder) {
    if (folder.empty())
      throw Error(ErrorCode::bad_scene, "solver.start_from is empty",
                  "name an earlier run's output folder, or leave start_from out");
    const std::filesystem::path dir = ctx.scene.base_dir / folder;  // an absolute folder stays itself
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec))
      throw Error(ErrorCode::bad_scene, "solver.start_from: " + dir.string() + " is not a folder",
                  "name an earlier run's output folder, which has <piece>/edges.csv (relative paths start at the "
                  "scene's folder)");
    int read = 0;
    for (Piece& piece : ctx.garment.pieces) {
      piece.strains.clear();
      const std::filesystem::path csv = dir / piece.name / "edges.csv";
      if (!std::filesystem::exists(csv, ec)) {
        ctx.warn(piece.name + ": start_from has no " + csv.string() + ", so the piece starts uniform");
        continue;
      }
      EdgesCsvStrains from_file = read_edges_csv_strains(csv, piece.mesh, piece.topology);
      if (!from_file.mismatch.empty()) {
        ctx.warn(piece.name + ": " + from_file.mismatch +
                 ": not the mesh that run solved (another file, cut or remesh target), so the piece starts uniform");
        continue;
      }
      piece.strains = std::move(from_file.strains);
      ++read;
    }
    return read;
  }

  StageInfo info_;
};

}  // namespace

std::unique_ptr<Stage> make_solve_relax_stage() { return std::make_unique<SolveRelaxStage>(); }

}  // namespace pattern::stages
