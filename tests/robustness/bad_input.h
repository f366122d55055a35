// The bad-input corpus: every case is a scene (and the files it names) that the `pattern` tool
// must refuse with exit status 1 or 2, a message on stderr that names the problem, no output
// folder (and no half-written staging folder) left behind, and no crash or hang.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "support/run_tool.h"

namespace pattern::robustness {

namespace fs = std::filesystem;

// A good mesh of the repository: the demo's front half-shell (r = 54.75 mm).
inline fs::path good_mesh() { return pattern::testing::source_dir() / "meshes" / "generated" / "cylinder_r54.75_front.obj"; }

// A JSON string literal for a path.
inline std::string quoted(const fs::path& p) {
  std::string out = "\"";
  for (char c : p.string()) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

inline void write_bytes(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// A scene with one piece made of `mesh`, plus `extra` top-level members (",\"k\": v" text).
inline std::string one_piece_scene(const fs::path& mesh, const std::string& extra = "", const std::string& units = "mm") {
  return "{\"units\": \"" + units + "\", \"pieces\": [{\"name\": \"p\", \"mesh\": " + quoted(mesh) + "}]" + extra + "}";
}

struct BadInput {
  std::string name;             // what is wrong, as a test label
  std::vector<std::string> command;  // "validate" or "run", plus extra flags
  std::string expected;         // a piece of the message that names the problem (case-sensitive)
  std::vector<int> exit_codes = {2};
};

// Names every entry in `dir` (for a message).
inline std::string listing(const fs::path& dir) {
  std::string out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) out += " " + e.path().filename().string();
  return out;
}

// How long the tool may take before it counts as hung. Every input here is refused within a
// few seconds in Release (the elephant with 106 holes since the flattening refuses its handles
// before the solve; its 500 solver iterations took 62 s under ASan + UBSan before that).
inline constexpr std::chrono::seconds hang_limit{60};

// Runs the tool on `scene_file` as `input` says and checks the four properties. The output
// folder is `dir/out` (given with --output for `run`; the scene's own "output" is `out` too).
inline void expect_refused(const BadInput& input, const fs::path& scene_file, const fs::path& dir) {
  SCOPED_TRACE(input.name);
  // The subcommand, the scene, then the flags (--only takes every word after it).
  std::vector<std::string> args{input.command.front(), scene_file.string()};
  args.insert(args.end(), input.command.begin() + 1, input.command.end());
  const fs::path out = dir / "out";
  if (args.front() == "run") {
    args.push_back("--output");
    args.push_back(out.string());
    args.push_back("--quiet");
  }
  const auto run = pattern::testing::run_tool(args, hang_limit, dir);
  EXPECT_FALSE(run.timed_out) << input.name << ": the tool hung (killed after " << hang_limit.count() << " s)";
  EXPECT_EQ(run.signal, 0) << input.name << ": the tool crashed with signal " << run.signal << "\n" << run.err;
  EXPECT_TRUE(std::find(input.exit_codes.begin(), input.exit_codes.end(), run.exit_code) != input.exit_codes.end())
      << input.name << ": exit status " << run.exit_code << "\nstdout: " << run.out << "\nstderr: " << run.err;
  EXPECT_NE(run.err.find("pattern: error"), std::string::npos) << input.name << ": no error message\n" << run.err;
  EXPECT_NE(run.err.find(input.expected), std::string::npos)
      << input.name << ": the message does not name the problem (expected \"" << input.expected << "\")\n"
      << run.err;
  EXPECT_FALSE(fs::exists(out)) << input.name << ": an output folder was left behind";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    EXPECT_EQ(name.find(".tmp-"), std::string::npos) << input.name << ": staging folder left behind: " << name;
  }
}

}  // namespace pattern::robustness
