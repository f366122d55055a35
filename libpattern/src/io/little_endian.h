// Unsigned little-endian integers in a file's bytes (3DS chunks, GLB headers). Private to src/io.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace pattern::detail {

// The `width`-byte (1 to 4) little-endian integer at `at`; the caller checks the bounds.
inline std::uint32_t little_endian(std::string_view bytes, std::size_t at, int width) {
  std::uint32_t v = 0;
  for (int k = 0; k < width; ++k) v |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + k])) << (8 * k);
  return v;
}

}  // namespace pattern::detail
