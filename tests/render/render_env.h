// Environment for tests that render: Mesa's shader cache in the build tree (the home
// folder may not be writable), set before the first GL context of the process.
#pragma once

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>

namespace quadsim::test {

class RenderEnvironment : public ::testing::Environment {
 public:
  void SetUp() override {
    const auto dir = std::filesystem::temp_directory_path() / "quadsim_mesa_shader_cache";
    std::filesystem::create_directories(dir);
    setenv("MESA_SHADER_CACHE_DIR", dir.c_str(), 0);
  }
};

}  // namespace quadsim::test
