#include "pattern/pipeline/pipeline.h"

#include <algorithm>
#include <chrono>
#include <set>

#include "pattern/error.h"

namespace pattern {
namespace {

bool contains(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

void check_stage_names(const Registry& registry, const std::vector<std::string>& names, const char* flag) {
  for (const auto& name : names)
    if (!registry.find(name)) {
      std::string known;
      for (const auto& s : registry.stages()) known += (known.empty() ? "" : ", ") + s->info().name;
      throw Error(ErrorCode::bad_usage, std::string(flag) + " " + name + ": no such stage", "stages: " + known);
    }
}

// Runs `work` for stage `name`; whatever it throws comes out as an Error that names the stage
// (its message ends with `suffix`), with the tool's exit codes.
template <class Work>
void as_stage(const std::string& name, const std::string& suffix, Work&& work) {
  try {
    work();
  } catch (const Error& e) {
    throw Error(e.code(), e.message() + suffix, e.hint()).with_context(name);
  } catch (const std::bad_alloc&) {
    throw Error(ErrorCode::solver_failed, name + ": out of memory" + suffix, "try a coarser mesh (a larger edge length)");
  } catch (const std::exception& e) {
    throw Error(ErrorCode::internal, name + ": " + e.what() + suffix, "this is a bug; please report it with the scene");
  }
}

// The stages after `costly` that will run, asked whether they must refuse the garment as it
// stands; their error names them, not the costly stage that was about to run.
void refuse_early_for_later_stages(const Plan& plan, const PlannedStage* costly, const Garment& garment) {
  bool later = false;
  for (const auto& planned : plan.stages) {
    if (&planned == costly) later = true;
    else if (later && planned.runs)
      as_stage(planned.stage->info().name, " (found before " + costly->stage->info().name + " ran)",
               [&] { planned.stage->refuse_early(garment, planned.options); });
  }
}

}  // namespace

Plan plan_run(const Registry& registry, const Scene& scene, const RunOptions& options) {
  check_stage_names(registry, options.only, "--only");
  check_stage_names(registry, options.skip, "--skip");
  for (const auto& name : options.only)
    if (contains(options.skip, name))
      throw Error(ErrorCode::bad_usage, name + " is given to both --only and --skip", "give it to one of them");

  // Every section of the scene must belong to a stage.
  for (const auto& [key, value] : scene.sections.items())
    if (!registry.owner_of_section(key)) {
      std::string allowed;
      for (const auto& k : scene_structural_keys()) allowed += (allowed.empty() ? "" : ", ") + k;
      for (const auto& s : registry.stages())
        if (!s->info().section.empty()) allowed += ", " + s->info().section;
      throw Error(ErrorCode::bad_scene, key + ": unknown key", "allowed top-level keys: " + allowed);
    }

  Plan plan;
  for (const auto& stage : registry.stages()) {
    const StageInfo& info = stage->info();
    PlannedStage planned;
    planned.stage = stage.get();
    planned.runs = true;
    nlohmann::json section;
    if (!info.section.empty() && scene.sections.contains(info.section)) section = scene.sections[info.section];
    if (section.is_boolean()) {
      if (!section.get<bool>()) {
        planned.runs = false;
        planned.reason = "disabled in the scene (\"" + info.section + "\": false)";
      }
      section = nullptr;
    }
    planned.options = Options::parse(info.options, section, info.section.empty() ? info.name : info.section);
    if (planned.runs && contains(options.skip, info.name)) {
      planned.runs = false;
      planned.reason = "skipped by --skip " + info.name;
    }
    if (planned.runs) {
      if (auto why = stage->not_needed(scene, planned.options)) {
        planned.runs = false;
        planned.reason = *why;
      }
    }
    plan.stages.push_back(std::move(planned));
  }

  if (!options.only.empty()) {
    // Keep the named stages and, walking backwards, every running stage that provides a fact
    // a kept stage needs.
    std::set<std::string> wanted;
    for (auto it = plan.stages.rbegin(); it != plan.stages.rend(); ++it) {
      const StageInfo& info = it->stage->info();
      const bool named = contains(options.only, info.name);
      bool provides_wanted = false;
      for (const auto& fact : info.provides) provides_wanted |= wanted.count(fact) > 0;
      if (named && !it->runs)
        throw Error(ErrorCode::bad_usage, "--only " + info.name + ": the stage cannot run: " + it->reason,
                    "change the scene so that it needs " + info.name);
      if (it->runs && (named || provides_wanted)) {
        for (const auto& fact : info.needs) wanted.insert(fact);
      } else if (it->runs) {
        it->runs = false;
        std::string list;
        for (const auto& n : options.only) list += (list.empty() ? "" : " ") + n;
        it->reason = "not asked for (--only " + list + ")";
      }
    }
  }

  // Needs are checked before anything runs.
  std::set<std::string> available;
  const bool by_flags = !options.only.empty() || !options.skip.empty();
  for (const auto& planned : plan.stages) {
    if (!planned.runs) continue;
    const StageInfo& info = planned.stage->info();
    for (const auto& need : info.needs)
      if (!available.count(need)) {
        std::string providers;
        for (const auto& p : plan.stages)
          if (contains(p.stage->info().provides, need))
            providers += (providers.empty() ? "" : ", ") + p.stage->info().name + (p.runs ? "" : " (skipped: " + p.reason + ")");
        throw Error(by_flags ? ErrorCode::bad_usage : ErrorCode::bad_scene,
                    info.name + " needs " + need + ", which no stage before it provides",
                    providers.empty() ? "no stage provides it" : "it comes from " + providers);
      }
    for (const auto& fact : info.provides) available.insert(fact);
  }
  return plan;
}

void run_planned_stages(const Plan& plan, const Scene& scene, Garment& garment, OutputDir& output, RunReport& report,
                        const ProgressFn& progress) {
  // Indexed, since a stage may send the run back to an earlier one (once): `again_until` is
  // the last stage of that second pass, and `again_because` why it runs.
  int pass = 1;
  size_t again_until = 0;
  std::string again_because;
  for (size_t i = 0; i < plan.stages.size(); ++i) {
    const PlannedStage& planned = plan.stages[i];
    const bool on_second_pass = pass == 2 && i <= again_until;
    if (on_second_pass && !planned.runs) continue;  // its skip is on record from the first pass
    // This stage's record. StageContext::record refers to it, so a stage must not add records.
    const size_t at = report.stages.size();
    report.stages.emplace_back();
    report.stages[at].name = planned.stage->info().name;
    if (on_second_pass) {
      report.stages[at].pass = 2;
      report.stages[at].again_because = again_because;
    }
    if (!planned.runs) {
      report.stages[at].status = StageStatus::skipped;
      report.stages[at].reason = planned.reason;
      continue;
    }
    const std::string name = report.stages[at].name;
    StageContext context{scene, planned.options, garment, output, report, report.stages[at], progress, std::nullopt};
    context.pass = on_second_pass ? 2 : 1;
    if (planned.stage->info().costly) refuse_early_for_later_stages(plan, &planned, garment);
    const auto start = std::chrono::steady_clock::now();
    as_stage(name, on_second_pass ? " (on its second pass)" : "", [&] {
      if (progress) progress(name, 0.0, on_second_pass ? "again" : "");
      planned.stage->run(context);
      if (progress) progress(name, 1.0, "");
    });
    StageRecord& done = report.stages[at];
    done.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (context.skipped_because) {
      done.status = StageStatus::skipped;
      done.reason = *context.skipped_because;
    } else {
      done.status = StageStatus::ran;
    }
    if (!context.run_again) continue;
    // Granted once per run, back to a stage before this one that runs in the plan.
    size_t from = i;
    for (size_t j = 0; j < i; ++j)
      if (plan.stages[j].stage->info().name == context.run_again->from) from = j;
    const std::string& asked = context.run_again->from;
    if (pass == 2)
      done.warnings.push_back("asked to run " + asked + " again, but this run did so already: " + context.run_again->reason);
    else if (from == i || !plan.stages[from].runs)
      done.warnings.push_back("asked to run " + asked + " again, which " +
                              (from == i ? "is not a stage before it" : "this run skips") + ": " + context.run_again->reason);
    else {
      pass = 2;
      again_until = i;
      again_because = context.run_again->reason + " (asked by " + name + ")";
      i = from - 1;  // size_t wraps at from = 0, and ++i brings it back
    }
  }
}

RunResult run_scene(const Registry& registry, const Scene& scene, const RunOptions& options) {
  const Plan plan = plan_run(registry, scene, options);
  OutputDir output(options.output ? *options.output : scene.output);
  Garment garment;
  garment.material = scene.material;
  RunResult result;
  RunReport& report = result.report;
  report.scene = scene.file.string();
  report.versions = library_versions();
  run_planned_stages(plan, scene, garment, output, report, options.progress);
  write_text_file(output.file("report.json"), report.to_json().dump(2) + "\n");
  output.commit();
  result.output = output.final_path();
  return result;
}

}  // namespace pattern
