// A stage: a thin, self-describing adapter that reads the scene and the garment, calls one
// algorithm, and writes the results back with its figures.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pattern/garment.h"
#include "pattern/io/output_dir.h"
#include "pattern/io/scene.h"
#include "pattern/options.h"
#include "pattern/report.h"

namespace pattern {

// What a stage can need and provide; the runner checks a chain with these before it runs.
namespace facts {
inline constexpr std::string_view mesh = "mesh";                // pieces with meshes, in mm
inline constexpr std::string_view valid_mesh = "valid_mesh";    // validated, topology built
inline constexpr std::string_view pieces_cut = "pieces_cut";    // cut along seam curves
inline constexpr std::string_view edge_kinds = "edge_kinds";    // boundary edges free or sewn
inline constexpr std::string_view anchors = "anchors";          // anchors snapped to vertices
inline constexpr std::string_view rest_lengths = "rest_lengths";
inline constexpr std::string_view flat_pattern = "flat_pattern";
inline constexpr std::string_view baselines = "baselines";
inline constexpr std::string_view files = "files";
}  // namespace facts

struct StageInfo {
  std::string name;     // "solve.relax"
  std::string summary;  // one line
  std::string section;  // the scene key holding its options ("solver"), or empty
  std::vector<OptionSpec> options;
  std::vector<std::string> needs;
  std::vector<std::string> provides;
  // Takes long enough (minutes on a scan) that a run which a later stage will refuse anyway
  // should fail before it: the runner first asks every later stage to `refuse_early`.
  bool costly = false;
};

// Progress of a long stage: fraction in [0, 1] and a short message. The tool decides whether
// and how to show it; the library never prints.
using ProgressFn = std::function<void(std::string_view stage, double fraction, std::string_view message)>;

struct StageContext {
  const Scene& scene;
  const Options& options;  // this stage's section, checked, defaults filled in
  Garment& garment;
  OutputDir& output;
  RunReport& report;
  StageRecord& record;  // this stage's entry: figures and warnings go here
  ProgressFn progress;  // may be empty

  // The report entry of one piece, where per-piece figures go.
  nlohmann::json& piece_report(const std::string& piece) { return report.pieces[piece]; }
  void warn(std::string text) { record.warnings.push_back(std::move(text)); }
  // Called by a stage that found at run time that it has nothing to do.
  void skip(std::string reason) { skipped_because = std::move(reason); }
  std::optional<std::string> skipped_because;

  // Called by a stage whose change to the garment leaves an earlier stage's result out of date
  // (flatten.lengths after it split a piece: the solve took the piece as one). The runner then
  // runs the stages from `stage` up to this one again, once per run: `pass` is 2 there, and a
  // request on the second pass is not granted (the stage should say what that leaves).
  void run_again_from(std::string stage, std::string reason) { run_again = RunAgain{std::move(stage), std::move(reason)}; }
  struct RunAgain {
    std::string from;    // the stage to run again from
    std::string reason;  // why, for the report
  };
  std::optional<RunAgain> run_again = std::nullopt;
  int pass = 1;
};

class Stage {
 public:
  virtual ~Stage() = default;
  virtual const StageInfo& info() const = 0;
  // Why this scene does not need the stage (nothing to do), or nullopt if it does.
  virtual std::optional<std::string> not_needed(const Scene& /*scene*/, const Options& /*options*/) const {
    return std::nullopt;
  }
  // Throws an Error this stage would throw when it ran, for what no stage between here and
  // there changes (a piece's topology after mesh.remesh), so that a doomed run fails in a
  // second, not after the solve. The runner calls it on every later stage that will run,
  // before each costly stage, with the garment as it stands then. Its checks must be ones `run`
  // makes too; `run` may still fail first on another piece, with another error.
  virtual void refuse_early(const Garment& /*garment*/, const Options& /*options*/) const {}
  // Throws Error on failure; the runner prefixes the stage's name.
  virtual void run(StageContext& context) const = 0;
};

}  // namespace pattern
