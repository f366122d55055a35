// An output folder that appears whole or not at all: files are written into a temporary
// sibling folder, which is renamed to the final name only when the run succeeds.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace pattern {

class OutputDir {
 public:
  // Creates `<final_dir>.tmp-<pid>-<n>` beside `final_dir`. Throws Error(io_failed).
  explicit OutputDir(std::filesystem::path final_dir);
  ~OutputDir();  // removes the temporary folder unless committed
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  // A path inside the temporary folder; parent folders are created. `relative` uses '/'.
  std::filesystem::path file(std::string_view relative) const;
  const std::filesystem::path& staging() const { return staging_; }
  const std::filesystem::path& final_path() const { return final_; }

  // Renames the temporary folder to the final one, replacing a previous output there.
  void commit();

 private:
  std::filesystem::path final_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

// Writes `text` to `path` and throws Error(io_failed) naming the file if that fails.
void write_text_file(const std::filesystem::path& path, std::string_view text);

// Formats a double with 17 significant digits, so it reads back bit for bit.
std::string full_precision(double value);

}  // namespace pattern
