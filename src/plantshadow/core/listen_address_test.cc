#include "plantshadow/core/listen_address.h"

#include <gtest/gtest.h>

namespace plantshadow {
namespace {

TEST(ListenAddress, ReadsHostAndPort) {
  auto a = ParseListenAddress("0.0.0.0:9000");
  ASSERT_TRUE(a.ok()) << a.error().ToString();
  EXPECT_EQ(a->host, "0.0.0.0");
  EXPECT_EQ(a->port, 9000);
}

TEST(ListenAddress, StripsIpv6BracketsAndTakesTheLastColon) {
  auto a = ParseListenAddress("[::1]:0");
  ASSERT_TRUE(a.ok()) << a.error().ToString();
  EXPECT_EQ(a->host, "::1");
  EXPECT_EQ(a->port, 0);
}

TEST(ListenAddress, RefusesWhatIsNotHostColonPortNamingTheFlag) {
  for (const char* bad : {"localhost", ":8080", "host:", "h:99999", "h:8x", "h:-1", "h: 80"}) {
    auto a = ParseListenAddress(bad, "--listen");
    ASSERT_FALSE(a.ok()) << bad;
    EXPECT_NE(a.error().message.find("--listen \"" + std::string(bad) + "\""), std::string::npos) << a.error().message;
  }
}

}  // namespace
}  // namespace plantshadow
