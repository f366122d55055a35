// Access to the third-party meshes in ../shared/meshes. Tests that need them skip, saying so,
// where the folder is absent; the meshes are never copied into the repository.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace pattern::testing {

// ../shared/meshes beside the source tree (override with PATTERN_SHARED_MESHES in the environment).
std::filesystem::path shared_meshes_dir();

// The path of `relative` inside it, or an empty path when absent.
std::filesystem::path shared_mesh(const std::string& relative);

}  // namespace pattern::testing

// Declares `var` as the path of a shared mesh, or skips the test with a clear message.
#define PATTERN_SHARED_MESH_OR_SKIP(var, relative)                                               \
  const std::filesystem::path var = ::pattern::testing::shared_mesh(relative);                  \
  if (var.empty())                                                                               \
  GTEST_SKIP() << "shared mesh '" << (relative) << "' not found under "                         \
               << ::pattern::testing::shared_meshes_dir() << " (needs ../shared beside the repository)"
