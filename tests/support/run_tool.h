// Runs the `pattern` executable as a user would, with a time limit, and captures its output.
#pragma once

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

namespace pattern::testing {

struct ToolRun {
  int exit_code = -1;  // -1 if it was killed by a signal or by the time limit
  bool timed_out = false;
  int signal = 0;  // the signal that ended it, or 0
  std::string out, err;
};

// Runs PATTERN_TOOL with `args` in `working_dir` (the current folder if empty).
ToolRun run_tool(const std::vector<std::string>& args, std::chrono::seconds limit = std::chrono::seconds(120),
                 const std::filesystem::path& working_dir = {});

// A fresh, empty temporary folder for one test, removed by the destructor.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// The source tree, for reading repository files (meshes/, docs/).
std::filesystem::path source_dir();

// Reads a whole file; empty if absent.
std::string read_file(const std::filesystem::path& path);

}  // namespace pattern::testing
