#include "plantshadow/camera/onvif/ws_security.h"

#include <vector>

#include <gtest/gtest.h>

namespace plantshadow {
namespace {

// Reference values computed independently with Python's hashlib/base64.
TEST(WsSecurity, PasswordDigestMatchesIndependentComputation) {
  std::string nonce;
  for (int i = 0; i < 16; ++i) nonce.push_back(static_cast<char>(i));
  EXPECT_EQ(Base64Encode(nonce), "AAECAwQFBgcICQoLDA0ODw==");
  EXPECT_EQ(WsPasswordDigest(nonce, "2026-12-12T12:00:00.000Z", "s3cret"), "WUawkB2vM88ETo3sFJz+bWwEclQ=");
}

TEST(WsSecurity, Base64RoundTripsAndRejectsBadText) {
  for (const std::string& s : std::vector<std::string>{"", "a", "ab", "abc", "abcd", std::string("\0\xff\x10", 3)}) {
    auto back = Base64Decode(Base64Encode(s));
    ASSERT_TRUE(back.ok());
    EXPECT_EQ(*back, s);
  }
  EXPECT_FALSE(Base64Decode("abc").ok());
  EXPECT_FALSE(Base64Decode("a$c=").ok());
}

TEST(WsSecurity, Md5HexOfRfc2617Example) {
  // RFC 2617 section 3.5: HA1 of Mufasa / testrealm@host.com / Circle Of Life.
  EXPECT_EQ(Md5Hex("Mufasa:testrealm@host.com:Circle Of Life"), "939e7578ed9e3c518a452acee763bce9");
}

TEST(WsSecurity, DateTimeRoundTrip) {
  EXPECT_EQ(XsdDateTimeUtc(1797076800.25), "2026-12-12T12:00:00.250Z");
  auto t = ParseXsdDateTimeUtc("2026-12-12T12:00:00.250Z");
  ASSERT_TRUE(t.ok());
  EXPECT_NEAR(*t, 1797076800.25, 1e-6);
  EXPECT_FALSE(ParseXsdDateTimeUtc("yesterday").ok());
}

TEST(WsSecurity, HeaderHoldsDigestNotPassword) {
  const std::string h = WsSecurityHeader("admin", "topsecret", 1797076800.0);
  EXPECT_EQ(h.find("topsecret"), std::string::npos);
  EXPECT_NE(h.find("<wsse:Username>admin</wsse:Username>"), std::string::npos);
  EXPECT_NE(h.find("#PasswordDigest"), std::string::npos);
  EXPECT_NE(h.find("<wsu:Created>2026-12-12T12:00:00.000Z</wsu:Created>"), std::string::npos);
}

}  // namespace
}  // namespace plantshadow
