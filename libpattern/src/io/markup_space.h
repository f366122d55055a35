// The four characters XML and JSON both take as white space between tokens (the COLLADA and
// glTF checks made before assimp reads a file). Private to src/io.
#pragma once

namespace pattern::detail {

inline bool is_markup_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

}  // namespace pattern::detail
