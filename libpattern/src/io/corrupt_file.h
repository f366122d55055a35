// The error of a file whose declared sizes do not fit in it, for the checks made before assimp
// reads a file (assimp_precheck.cpp, fbx_precheck.cpp). Private to src/io.
#pragma once

#include <string>

#include "pattern/error.h"

namespace pattern::detail {

inline constexpr const char* sizes_hint =
    "the file is corrupt or truncated (the sizes it declares do not fit in it); export it again";

inline Error corrupt(const std::string& what, const std::string& message, const char* hint = sizes_hint) {
  return Error(ErrorCode::bad_mesh, what + ": " + message, hint);
}

}  // namespace pattern::detail
