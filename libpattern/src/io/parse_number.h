// One number from a token of text, for the readers of src/io. Private to src/io.
#pragma once

#include <charconv>
#include <string_view>

namespace pattern::detail {

// The whole token as a number of type T (a leading '+' allowed, as OBJ, OFF and PLY writers
// put one): false where it is empty, not a number, out of T's range or followed by anything.
template <class T>
bool parse_number(std::string_view token, T& value) {
  if (token.empty()) return false;
  if (token.front() == '+') token.remove_prefix(1);
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && ptr == token.data() + token.size();
}

}  // namespace pattern::detail
