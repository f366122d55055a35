#include "pattern/pipeline/pipeline.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "pattern/error.h"
#include "support/run_tool.h"

namespace pattern {
namespace {

namespace fs = std::filesystem;

// A stage for testing the runner: it logs that it ran, optionally fails, and needs/provides
// what it is told.
class FakeStage final : public Stage {
 public:
  FakeStage(std::string name, std::vector<std::string> needs, std::vector<std::string> provides, std::vector<std::string>* log,
            std::string section = {}, std::optional<std::string> not_needed_reason = {}, bool fails = false)
      : log_(log), not_needed_(std::move(not_needed_reason)), fails_(fails) {
    info_.name = std::move(name);
    info_.summary = "fake";
    info_.section = std::move(section);
    info_.needs = std::move(needs);
    info_.provides = std::move(provides);
    if (!info_.section.empty())
      info_.options = {{.name = "level", .type = OptionType::integer, .default_value = 3, .min = 0.0, .max = 10.0, .help = "a level"}};
  }
  const StageInfo& info() const override { return info_; }
  std::optional<std::string> not_needed(const Scene&, const Options&) const override { return not_needed_; }
  void refuse_early(const Garment&, const Options&) const override {
    log_->push_back(info_.name + " checked");
    if (refuses_early) throw Error(ErrorCode::bad_mesh, "the piece has a handle", "cut it");
  }
  bool refuses_early = false;
  std::optional<std::string> asks_again_from;  // on every pass
  StageInfo& info_to_change() { return info_; }
  void run(StageContext& ctx) const override {
    log_->push_back(info_.name + (ctx.pass == 2 ? " again" : ""));
    if (asks_again_from) ctx.run_again_from(*asks_again_from, "its lengths changed");
    if (!info_.section.empty()) ctx.record.figures["level"] = ctx.options.integer("level");
    write_text_file(ctx.output.file(info_.name + ".txt"), "ran\n");
    if (fails_) throw Error(ErrorCode::solver_failed, "it broke", "fix it");
  }

 private:
  StageInfo info_;
  std::vector<std::string>* log_;
  std::optional<std::string> not_needed_;
  bool fails_;
};

struct Fixture {
  std::vector<std::string> log;
  Registry registry;
  Scene scene;
  testing::TempDir dir;
  Fixture(bool fail_last = false) {
    registry.add(std::make_unique<FakeStage>("a.read", std::vector<std::string>{}, std::vector<std::string>{"mesh"}, &log));
    registry.add(std::make_unique<FakeStage>("b.optional", std::vector<std::string>{"mesh"}, std::vector<std::string>{"mesh"}, &log,
                                             "optional", "the scene does not ask for it"));
    registry.add(std::make_unique<FakeStage>("c.solve", std::vector<std::string>{"mesh"}, std::vector<std::string>{"lengths"}, &log,
                                             "solver"));
    registry.add(std::make_unique<FakeStage>("d.flat", std::vector<std::string>{"lengths"}, std::vector<std::string>{"pattern"}, &log));
    registry.add(std::make_unique<FakeStage>("e.write", std::vector<std::string>{"mesh"}, std::vector<std::string>{"files"}, &log,
                                             "", std::nullopt, fail_last));
    scene.output = dir / "out";
  }
};

std::string status_of(const RunReport& report, const std::string& name) {
  for (const auto& s : report.stages)
    if (s.name == name) return std::string(to_string(s.status)) + (s.reason.empty() ? "" : ": " + s.reason);
  return "absent";
}

TEST(pipeline, runs_stages_in_order_and_reports_why_one_was_skipped) {
  Fixture f;
  f.scene.sections["solver"] = {{"level", 7}};
  const RunResult result = run_scene(f.registry, f.scene, {});
  EXPECT_EQ(f.log, (std::vector<std::string>{"a.read", "c.solve", "d.flat", "e.write"}));
  EXPECT_EQ(status_of(result.report, "b.optional"), "skipped: the scene does not ask for it");
  EXPECT_EQ(result.report.stages[2].figures["level"], 7);
  EXPECT_TRUE(fs::is_regular_file(f.dir / "out" / "report.json"));
  const auto report = nlohmann::json::parse(testing::read_file(f.dir / "out" / "report.json"));
  EXPECT_EQ(report["stages"][1]["status"], "skipped");
  EXPECT_TRUE(report["versions"].contains("cgal"));
}

TEST(pipeline, a_section_set_to_false_disables_its_stage) {
  Fixture f;
  f.scene.sections["solver"] = false;
  EXPECT_THROW(
      {
        try {
          plan_run(f.registry, f.scene, {});
        } catch (const Error& e) {
          EXPECT_EQ(e.code(), ErrorCode::bad_scene);
          EXPECT_NE(e.message().find("d.flat needs lengths"), std::string::npos) << e.message();
          EXPECT_NE(e.hint().find("c.solve (skipped: disabled in the scene"), std::string::npos) << e.hint();
          throw;
        }
      },
      Error);
  EXPECT_TRUE(f.log.empty());
}

TEST(pipeline, skip_that_starves_a_later_stage_is_an_error_before_anything_runs) {
  Fixture f;
  RunOptions options;
  options.skip = {"c.solve"};
  try {
    run_scene(f.registry, f.scene, options);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::bad_usage);
  }
  EXPECT_TRUE(f.log.empty());
  EXPECT_FALSE(fs::exists(f.dir / "out"));
}

TEST(pipeline, only_runs_the_named_stage_and_what_it_needs) {
  Fixture f;
  RunOptions options;
  options.only = {"d.flat"};
  const RunResult result = run_scene(f.registry, f.scene, options);
  EXPECT_EQ(f.log, (std::vector<std::string>{"a.read", "c.solve", "d.flat"}));
  EXPECT_EQ(status_of(result.report, "e.write"), "skipped: not asked for (--only d.flat)");
}

TEST(pipeline, unknown_stage_names_and_sections_are_refused) {
  Fixture f;
  RunOptions options;
  options.only = {"solve.magic"};
  try {
    plan_run(f.registry, f.scene, options);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::bad_usage);
    EXPECT_NE(e.hint().find("a.read"), std::string::npos);
  }
  f.scene.sections["solvr"] = nlohmann::json::object();
  try {
    plan_run(f.registry, f.scene, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::bad_scene);
    EXPECT_NE(e.message().find("solvr: unknown key"), std::string::npos);
  }
}

TEST(pipeline, a_failed_run_leaves_no_output_folder_and_keeps_the_previous_one) {
  Fixture ok;
  run_scene(ok.registry, ok.scene, {});
  ASSERT_TRUE(fs::exists(ok.dir / "out" / "e.write.txt"));

  Fixture failing(true);
  failing.scene.output = ok.dir / "out";
  try {
    run_scene(failing.registry, failing.scene, {});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::solver_failed);
    EXPECT_EQ(e.message(), "e.write: it broke");
  }
  // The earlier good output is untouched and no temporary folder is left behind.
  EXPECT_TRUE(fs::exists(ok.dir / "out" / "report.json"));
  int entries = 0;
  for (const auto& entry : fs::directory_iterator(ok.dir.path())) entries += entry.path().filename() != "out";
  EXPECT_EQ(entries, 0);

  Fixture fresh(true);
  EXPECT_THROW(run_scene(fresh.registry, fresh.scene, {}), Error);
  EXPECT_FALSE(fs::exists(fresh.dir / "out"));
}

// A costly stage first asks every later stage that will run whether it must refuse the
// garment anyway; one that does fails the run before the costly stage starts, under its own name.
TEST(pipeline, a_later_stage_that_must_refuse_fails_the_run_before_a_costly_stage_runs) {
  std::vector<std::string> log;
  Registry registry;
  registry.add(std::make_unique<FakeStage>("a.read", std::vector<std::string>{}, std::vector<std::string>{"mesh"}, &log));
  auto solve = std::make_unique<FakeStage>("c.solve", std::vector<std::string>{"mesh"}, std::vector<std::string>{"lengths"}, &log);
  solve->info_to_change().costly = true;
  registry.add(std::move(solve));
  auto flat = std::make_unique<FakeStage>("d.flat", std::vector<std::string>{"lengths"}, std::vector<std::string>{"pattern"}, &log);
  flat->refuses_early = true;
  registry.add(std::move(flat));
  registry.add(std::make_unique<FakeStage>("e.write", std::vector<std::string>{"mesh"}, std::vector<std::string>{"files"}, &log,
                                           "", "the scene does not ask for it"));
  testing::TempDir dir;
  Scene scene;
  scene.output = dir / "out";
  try {
    run_scene(registry, scene, {});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::bad_mesh);
    EXPECT_EQ(e.message(), "d.flat: the piece has a handle (found before c.solve ran)");
    EXPECT_EQ(e.hint(), "cut it");
  }
  // The stage before ran, the costly one did not, and a skipped stage was not asked.
  EXPECT_EQ(log, (std::vector<std::string>{"a.read", "d.flat checked"}));
  EXPECT_FALSE(fs::exists(dir / "out"));

  // With --only c.solve the refusing stage does not run, so it is not asked.
  log.clear();
  RunOptions only;
  only.only = {"c.solve"};
  run_scene(registry, scene, only);
  EXPECT_EQ(log, (std::vector<std::string>{"a.read", "c.solve"}));
}

// The chain of Fixture with d.flat asking to run again from `from`.
RunResult run_asking_again_from(std::vector<std::string>& log, const std::string& from, const fs::path& out) {
  Registry registry;
  registry.add(std::make_unique<FakeStage>("a.read", std::vector<std::string>{}, std::vector<std::string>{"mesh"}, &log));
  registry.add(std::make_unique<FakeStage>("b.optional", std::vector<std::string>{"mesh"}, std::vector<std::string>{"mesh"},
                                           &log, "optional", "the scene does not ask for it"));
  registry.add(std::make_unique<FakeStage>("c.solve", std::vector<std::string>{"mesh"}, std::vector<std::string>{"lengths"}, &log));
  auto flat = std::make_unique<FakeStage>("d.flat", std::vector<std::string>{"lengths"}, std::vector<std::string>{"pattern"}, &log);
  flat->asks_again_from = from;
  registry.add(std::move(flat));
  registry.add(std::make_unique<FakeStage>("e.write", std::vector<std::string>{"mesh"}, std::vector<std::string>{"files"}, &log));
  Scene scene;
  scene.output = out;
  return run_scene(registry, scene, {});
}

TEST(pipeline, a_stage_sends_the_run_back_to_an_earlier_stage_once_and_the_report_says_why) {
  std::vector<std::string> log;
  testing::TempDir dir;
  const RunResult result = run_asking_again_from(log, "c.solve", dir / "out");
  // d.flat asks on both passes; the second request is not granted, and the run goes on.
  EXPECT_EQ(log, (std::vector<std::string>{"a.read", "c.solve", "d.flat", "c.solve again", "d.flat again", "e.write"}));
  const auto report = nlohmann::json::parse(testing::read_file(dir / "out" / "report.json"));
  std::vector<std::string> names;
  for (const auto& s : report["stages"]) names.push_back(s["name"].get<std::string>() + (s.contains("pass") ? " 2" : ""));
  EXPECT_EQ(names, (std::vector<std::string>{"a.read", "b.optional", "c.solve", "d.flat", "c.solve 2", "d.flat 2", "e.write"}));
  for (const int i : {4, 5}) {
    EXPECT_EQ(report["stages"][i]["status"], "ran");
    EXPECT_EQ(report["stages"][i]["again_because"], "its lengths changed (asked by d.flat)");
  }
  EXPECT_FALSE(report["stages"][3].contains("warnings"));
  ASSERT_EQ(report["stages"][5]["warnings"].size(), 1u);
  EXPECT_EQ(report["stages"][5]["warnings"][0], "asked to run c.solve again, but this run did so already: its lengths changed");
}

// Back to the first stage: the run goes round once more from the start, and the stage the plan
// skips on the way is not recorded again.
TEST(pipeline, a_stage_can_send_the_run_back_to_the_first_stage) {
  std::vector<std::string> log;
  testing::TempDir dir;
  const RunResult result = run_asking_again_from(log, "a.read", dir / "out");
  EXPECT_EQ(log, (std::vector<std::string>{"a.read", "c.solve", "d.flat", "a.read again", "c.solve again", "d.flat again", "e.write"}));
  std::vector<std::string> names;
  for (const auto& s : result.report.stages) names.push_back(s.name + (s.pass == 2 ? " 2" : ""));
  EXPECT_EQ(names, (std::vector<std::string>{"a.read", "b.optional", "c.solve", "d.flat", "a.read 2", "c.solve 2", "d.flat 2", "e.write"}));
}

TEST(pipeline, a_request_to_run_a_skipped_or_later_stage_again_is_refused_with_a_warning) {
  for (const auto& [from, why] : std::vector<std::pair<std::string, std::string>>{
           {"b.optional", "which this run skips"}, {"e.write", "which is not a stage before it"}, {"z.none", "which is not a stage before it"}}) {
    SCOPED_TRACE(from);
    std::vector<std::string> log;
    testing::TempDir dir;
    const RunResult result = run_asking_again_from(log, from, dir / "out");
    EXPECT_EQ(log, (std::vector<std::string>{"a.read", "c.solve", "d.flat", "e.write"}));
    ASSERT_EQ(result.report.stages.size(), 5u);
    ASSERT_EQ(result.report.stages[3].warnings.size(), 1u);
    EXPECT_EQ(result.report.stages[3].warnings[0], "asked to run " + from + " again, " + why + ": its lengths changed");
  }
}

TEST(registry, builtin_stages_form_a_valid_chain_with_documented_options) {
  const Registry& registry = builtin_registry();
  std::set<std::string> names, sections, available;
  for (const auto& stage : registry.stages()) {
    const auto& info = stage->info();
    EXPECT_TRUE(names.insert(info.name).second) << info.name;
    if (!info.section.empty()) EXPECT_TRUE(sections.insert(info.section).second) << info.section;
    EXPECT_FALSE(info.summary.empty()) << info.name;
    for (const auto& need : info.needs) EXPECT_TRUE(available.count(need)) << info.name << " needs " << need;
    for (const auto& fact : info.provides) available.insert(fact);
    for (const auto& option : info.options) EXPECT_FALSE(option.help.empty()) << info.name << "." << option.name;
  }
  for (const char* expected : {"io.import", "mesh.validate", "mesh.remesh", "seams.cut", "seams.tag", "solve.relax",
                               "flatten.lengths", "baseline.lscm", "baseline.arap", "baseline.shrink", "io.export"})
    EXPECT_TRUE(names.count(expected)) << expected;
  // The solve is what a doomed run must not wait for (refuse_early).
  EXPECT_TRUE(registry.find("solve.relax")->info().costly);
}

TEST(options, defaults_fill_in_and_values_are_checked) {
  const std::vector<OptionSpec> specs = {
      {.name = "mode", .type = OptionType::choice, .default_value = "default", .choices = {"default", "paper"}, .help = "m"},
      {.name = "iterations", .type = OptionType::integer, .default_value = 500, .min = 1.0, .help = "i"},
      {.name = "edge", .type = OptionType::number, .unit = "mm", .help = "e"},
  };
  const Options o = Options::parse(specs, nlohmann::json::object(), "solver");
  EXPECT_EQ(o.string("mode"), "default");
  EXPECT_EQ(o.integer("iterations"), 500);
  EXPECT_FALSE(o.has("edge"));
  for (const char* bad : {R"({"mode": "fast"})", R"({"iterations": 0})", R"({"iterations": 2.5})", R"({"edge": "4"})", R"({"x": 1})"})
    EXPECT_THROW(Options::parse(specs, nlohmann::json::parse(bad), "solver"), Error) << bad;
}

}  // namespace
}  // namespace pattern
