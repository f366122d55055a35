#pragma once

#include <iostream>

#include "pattern/error.h"

namespace pattern::tool {

inline void print_error(const Error& e) {
  std::cerr << "pattern: error (" << to_string(e.code()) << "): " << e.message() << "\n";
  if (!e.hint().empty()) std::cerr << "  hint: " << e.hint() << "\n";
}

}  // namespace pattern::tool
