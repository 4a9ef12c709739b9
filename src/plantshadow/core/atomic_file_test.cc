#include "plantshadow/core/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace plantshadow {
namespace {

namespace fs = std::filesystem;

fs::path TempDir() {
  auto dir = fs::temp_directory_path() / ("ps_atomic_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

TEST(AtomicFile, WritesAndReplacesWholeFile) {
  const auto dir = TempDir();
  const auto file = dir / "sub" / "layout.json";
  ASSERT_TRUE(WriteFileAtomically(file, "first").ok());
  ASSERT_TRUE(WriteFileAtomically(file, "second version").ok());
  auto read = ReadFile(file);
  ASSERT_TRUE(read.ok());
  EXPECT_EQ(*read, "second version");
  // No temporary sibling is left behind.
  int entries = 0;
  for (const auto& e : fs::directory_iterator(file.parent_path())) entries += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(entries, 1);
  fs::remove_all(dir);
}

TEST(AtomicFile, FailedWriteKeepsEarlierResult) {
  const auto dir = TempDir();
  const auto file = dir / "report.json";
  ASSERT_TRUE(WriteFileAtomically(file, "good").ok());
  // A folder where the target should be cannot be replaced by rename.
  const auto blocked = dir / "blocked";
  fs::create_directories(blocked / "inner");
  const Status s = WriteFileAtomically(blocked, "bad");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("blocked"), std::string::npos);
  EXPECT_EQ(*ReadFile(file), "good");
  fs::remove_all(dir);
}

TEST(AtomicFile, ReadMissingFileNamesIt) {
  auto r = ReadFile("/nonexistent/plant.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kIo);
  EXPECT_NE(r.error().message.find("/nonexistent/plant.yaml"), std::string::npos);
}

}  // namespace
}  // namespace plantshadow
