// A file's bytes, for the readers of src/io. Private to src/io.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "pattern/error.h"

namespace pattern::detail {

// Throws Error(io_failed) where `file` does not exist (with `missing_hint`) or cannot be read,
// and Error(`folder_code`, with `folder_hint`) where it is a folder, not the `kind` of file
// asked for.
std::string read_whole_file(const std::filesystem::path& file, std::string_view kind, ErrorCode folder_code,
                            std::string_view missing_hint, std::string_view folder_hint);

}  // namespace pattern::detail
