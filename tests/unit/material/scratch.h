#pragma once

#include <mesotile/core/file.h>
#include <mesotile/image/image.h>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

namespace mesotile::test {

// A fresh folder with a small tileable height map h.png (16x16) in it, one per test (ctest runs the
// tests of a program in parallel processes: a folder shared by two tests is removed under the other).
inline fs::path material_scratch(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string test = info ? std::string(info->test_suite_name()) + "." + info->name() : "none";
  const fs::path dir = fs::path(MESOTILE_TEST_BINARY_DIR) / "scratch" / "material" / name / test;
  fs::remove_all(dir);
  fs::create_directories(dir);
  Image h(16, 16, 1);
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 16; ++i) h.at(i, j, 0) = float(0.5 + 0.4 * std::sin(6.2831853 * i / 16) * std::cos(6.2831853 * j / 16));
  write_png8(dir / "h.png", h);
  return dir;
}

inline fs::path write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

}  // namespace mesotile::test
