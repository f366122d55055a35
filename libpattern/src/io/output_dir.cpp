#include "pattern/io/output_dir.h"

#include <unistd.h>

#include <atomic>
#include <charconv>
#include <fstream>
#include <system_error>

#include "pattern/error.h"

namespace pattern {

namespace fs = std::filesystem;

OutputDir::OutputDir(fs::path final_dir) : final_(fs::absolute(std::move(final_dir)).lexically_normal()) {
  static std::atomic<int> counter{0};
  if (final_.filename().empty()) final_ = final_.parent_path();
  std::error_code ec;
  fs::create_directories(final_.parent_path(), ec);
  if (ec)
    throw Error(ErrorCode::io_failed, "cannot create the folder " + final_.parent_path().string() + ": " + ec.message(),
                "choose another --output folder");
  staging_ = final_.parent_path() /
             (final_.filename().string() + ".tmp-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
  fs::remove_all(staging_, ec);
  fs::create_directory(staging_, ec);
  if (ec)
    throw Error(ErrorCode::io_failed, "cannot create the temporary output folder " + staging_.string() + ": " + ec.message(),
                "check that the output's parent folder is writable");
}

OutputDir::~OutputDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

fs::path OutputDir::file(std::string_view relative) const {
  const fs::path path = staging_ / fs::path(relative).lexically_normal();
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  if (ec) throw Error(ErrorCode::io_failed, "cannot create " + path.parent_path().string() + ": " + ec.message());
  return path;
}

void OutputDir::commit() {
  std::error_code ec;
  fs::path old;
  if (fs::exists(final_, ec)) {
    old = final_.parent_path() / (final_.filename().string() + ".old-" + std::to_string(getpid()));
    fs::remove_all(old, ec);
    fs::rename(final_, old, ec);
    if (ec)
      throw Error(ErrorCode::io_failed, "cannot replace the previous output " + final_.string() + ": " + ec.message(),
                  "remove it, or choose another --output folder");
  }
  fs::rename(staging_, final_, ec);
  if (ec) {
    if (!old.empty()) fs::rename(old, final_);
    throw Error(ErrorCode::io_failed, "cannot move the output into place at " + final_.string() + ": " + ec.message());
  }
  committed_ = true;
  if (!old.empty()) fs::remove_all(old, ec);
}

void write_text_file(const fs::path& path, std::string_view text) {
  std::ofstream out(path, std::ios::binary);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) throw Error(ErrorCode::io_failed, "cannot write " + path.string(), "check the disk space and permissions");
}

std::string full_precision(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, 17);
  return std::string(buffer, result.ptr);
}

}  // namespace pattern
