#include <mesotile/core/error.h>
#include <mesotile/core/file.h>

#include <gtest/gtest.h>

#include <fstream>

using namespace mesotile;

namespace {
fs::path scratch(const std::string& name) {
  fs::path dir = fs::path(MESOTILE_TEST_BINARY_DIR) / "scratch" / "file_test";
  fs::create_directories(dir);
  fs::remove_all(dir / name);
  return dir / name;
}
std::size_t files_in(const fs::path& dir) {
  return std::distance(fs::directory_iterator(dir), fs::directory_iterator{});
}
}  // namespace

TEST(File, AtomicWriteRoundTripsAndCreatesFolders) {
  const fs::path path = scratch("nested") / "a" / "b.bin";
  const std::vector<std::uint8_t> bytes{0, 1, 2, 255, 128};
  write_file_atomic(path, bytes);
  EXPECT_EQ(read_binary_file(path), bytes);
  write_file_atomic(path, std::string_view("replaced"));
  EXPECT_EQ(read_text_file(path), "replaced");
  EXPECT_EQ(files_in(path.parent_path()), 1u) << "no temporary file may remain";
}

TEST(File, FailedWriteKeepsThePreviousFileAndLeavesNoTemporary) {
  const fs::path dir = scratch("keep");
  fs::create_directories(dir);
  const fs::path path = dir / "image.png";
  write_file_atomic(path, std::string_view("old content"));
  EXPECT_THROW(write_file_atomic_with(path,
                                      [](const fs::path& temp) {
                                        std::ofstream(temp) << "half written";
                                        throw std::runtime_error("writer died");
                                      }),
               std::runtime_error);
  EXPECT_EQ(read_text_file(path), "old content");
  EXPECT_EQ(files_in(dir), 1u);
}

TEST(File, TemporaryKeepsExtensionForFormatDetection) {
  const fs::path temp = temporary_path_for("/x/y/frame.exr");
  EXPECT_EQ(temp.extension(), ".exr");
  EXPECT_EQ(temp.parent_path(), "/x/y");
  EXPECT_NE(temp, temporary_path_for("/x/y/frame.exr"));
}

TEST(File, MissingFileIsFileNotFoundNamingThePath) {
  try {
    read_text_file("/nonexistent/mesotile.toml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), ErrorId::FileNotFound);
    EXPECT_EQ(e.file(), "/nonexistent/mesotile.toml");
  }
}

TEST(File, DirectoryIsUnreadable) {
  try {
    read_text_file(fs::temp_directory_path());
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), ErrorId::FileUnreadable);
  }
}

TEST(File, UnwritableTargetIsFileWriteFailed) {
  try {
    write_file_atomic("/proc/mesotile-cannot-write/x.bin", std::string_view("x"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), ErrorId::FileWriteFailed);
  }
}
