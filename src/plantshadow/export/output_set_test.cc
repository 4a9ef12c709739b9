#include "plantshadow/export/output_set.h"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include "plantshadow/export/export_test_util.h"

namespace plantshadow {
namespace {

TEST(OutputSetTest, CommitWritesEveryFileAndNoStagingRemains) {
  const auto dir = testing::TempDir("outset");
  OutputSet set;
  set.Add("a.txt", "alpha");
  set.Add("sub/b.txt", "beta");
  ASSERT_TRUE(set.Commit(dir).ok());
  EXPECT_EQ(testing::Slurp(dir / "a.txt"), "alpha");
  EXPECT_EQ(testing::Slurp(dir / "sub" / "b.txt"), "beta");
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().rfind(".staging", 0), std::string::npos);
    ++entries;
  }
  EXPECT_EQ(entries, 2);
}

TEST(OutputSetTest, AFailedWriteLeavesTheEarlierSetWhole) {
  if (::geteuid() == 0) GTEST_SKIP() << "root ignores file permissions; the failure cannot be provoked";
  const auto dir = testing::TempDir("outset_fail");
  OutputSet good;
  good.Add("a.txt", "old a");
  good.Add("z/b.txt", "old b");
  ASSERT_TRUE(good.Commit(dir).ok());
  // A read-only sub-folder in the staging area's way: make the folder itself
  // read-only so the staging folder cannot be created.
  ::chmod(dir.c_str(), 0500);
  OutputSet next;
  next.Add("a.txt", "new a");
  next.Add("z/b.txt", "new b");
  const Status s = next.Commit(dir);
  ::chmod(dir.c_str(), 0700);
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(testing::Slurp(dir / "a.txt"), "old a");
  EXPECT_EQ(testing::Slurp(dir / "z" / "b.txt"), "old b");
}

}  // namespace
}  // namespace plantshadow
