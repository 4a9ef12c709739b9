#include "plantshadow/core/ascii.h"

#include <gtest/gtest.h>

namespace plantshadow {
namespace {

TEST(Ascii, LowerChangesOnlyAsciiLetters) {
  EXPECT_EQ(AsciiLower("Content-Type: Multipart/X-Mixed-Replace"), "content-type: multipart/x-mixed-replace");
  // Bytes above 0x7f (UTF-8 "Ä" = C3 84) and digits, signs stay as they are.
  EXPECT_EQ(AsciiLower("\xC3\x84Z09-_@[`{"), "\xC3\x84z09-_@[`{");
  EXPECT_EQ(AsciiLower(""), "");
}

TEST(Ascii, TrimTakesSpaceTabCrLfFromBothEndsOnly) {
  for (char c : {' ', '\t', '\r', '\n'}) EXPECT_TRUE(IsAsciiSpace(c)) << int{c};
  for (char c : {'\v', '\f', 'a', '\0'}) EXPECT_FALSE(IsAsciiSpace(c)) << int{c};
  EXPECT_EQ(TrimAsciiSpace(" \t\r\n boundary=--myboundary \r\n"), "boundary=--myboundary");
  EXPECT_EQ(TrimAsciiSpace("a b\tc"), "a b\tc");
  EXPECT_EQ(TrimAsciiSpace(" \t\r\n"), "");
  EXPECT_EQ(TrimAsciiSpace("\v x \f"), "\v x \f");  // not HTTP white space
}

}  // namespace
}  // namespace plantshadow
