#include "io/read_whole_file.h"

#include <fstream>
#include <sstream>

namespace pattern::detail {

std::string read_whole_file(const std::filesystem::path& file, std::string_view kind, ErrorCode folder_code,
                            std::string_view missing_hint, std::string_view folder_hint) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec))
    throw Error(ErrorCode::io_failed, file.string() + ": no such file", std::string(missing_hint));
  if (std::filesystem::is_directory(file, ec))
    throw Error(folder_code, file.string() + ": is a folder, not " + std::string(kind), std::string(folder_hint));
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(ErrorCode::io_failed, file.string() + ": cannot be opened for reading", "check its permissions");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw Error(ErrorCode::io_failed, file.string() + ": reading failed", "check the disk and the file");
  return std::move(buffer).str();
}

}  // namespace pattern::detail
