#include "plantshadow/camera/emulator/digest_auth.h"

#include <gtest/gtest.h>

#include "plantshadow/camera/http/http_digest.h"
#include "plantshadow/camera/onvif/ws_security.h"

namespace plantshadow {
namespace {

// A client's answer computed from the RFC 2617 formulas, independently of Check().
std::string Answer(const std::string& challenge, const std::string& user, const std::string& password,
                   const std::string& method, const std::string& uri) {
  auto c = ParseDigestParams(challenge);
  const std::string ha1 = Md5Hex(user + ":" + c["realm"] + ":" + password);
  const std::string ha2 = Md5Hex(method + ":" + uri);
  const std::string response = Md5Hex(ha1 + ":" + c["nonce"] + ":00000001:abcdef:auth:" + ha2);
  return "Digest username=\"" + user + "\", realm=\"" + c["realm"] + "\", nonce=\"" + c["nonce"] + "\", uri=\"" +
         uri + "\", qop=auth, nc=00000001, cnonce=\"abcdef\", response=\"" + response + "\", opaque=\"" +
         c["opaque"] + "\"";
}

TEST(DigestAuth, ParsesQuotedAndBareParameters) {
  auto p = ParseDigestParams(R"(Digest realm="a, b", qop=auth,nc=00000001 , uri="/x?y=\"z\"")");
  EXPECT_EQ(p["realm"], "a, b");
  EXPECT_EQ(p["qop"], "auth");
  EXPECT_EQ(p["nc"], "00000001");
  EXPECT_EQ(p["uri"], "/x?y=\"z\"");
}

TEST(DigestAuth, AcceptsRightAndRejectsWrongOrStale) {
  DigestAuthenticator auth("cam", "admin", "pw");
  const std::string challenge = auth.Challenge(100.0);
  const std::string uri = "/axis-cgi/com/ptz.cgi?query=position";
  using O = DigestAuthenticator::Outcome;
  EXPECT_EQ(auth.Check(Answer(challenge, "admin", "pw", "GET", uri), "GET", uri, 101.0), O::kOk);
  EXPECT_EQ(auth.Check(Answer(challenge, "admin", "bad", "GET", uri), "GET", uri, 101.0), O::kWrongCredentials);
  EXPECT_EQ(auth.Check(Answer(challenge, "root", "pw", "GET", uri), "GET", uri, 101.0), O::kWrongCredentials);
  EXPECT_EQ(auth.Check(Answer(challenge, "admin", "pw", "GET", uri), "POST", uri, 101.0), O::kWrongCredentials);
  EXPECT_EQ(auth.Check(Answer(challenge, "admin", "pw", "GET", uri), "GET", "/other", 101.0), O::kMalformed);
  EXPECT_EQ(auth.Check(Answer(challenge, "admin", "pw", "GET", uri), "GET", uri, 1000.0), O::kStale);
  EXPECT_EQ(auth.Check("", "GET", uri, 101.0), O::kMissing);
  EXPECT_EQ(auth.Check("Basic YWRtaW46cHc=", "GET", uri, 101.0), O::kMissing);
  // A nonce this server did not issue.
  DigestAuthenticator other("cam", "admin", "pw");
  EXPECT_EQ(auth.Check(Answer(other.Challenge(100.0), "admin", "pw", "GET", uri), "GET", uri, 101.0),
            O::kWrongCredentials);
}

// SHA-256 challenges (RFC 7616), and an nc that does not grow on its nonce is a replay.
TEST(DigestAuth, Sha256AndNonceCountReplay) {
  DigestAuthenticator auth("cam", "admin", "pw", 300, "SHA-256");
  const std::string challenge = auth.Challenge(100.0);
  EXPECT_NE(challenge.find("algorithm=SHA-256"), std::string::npos);
  auto c = ParseDigestParams(challenge);
  const std::string uri = "/onvif/ptz_service";
  auto sha = [](const std::string& s) { return DigestHashHex(DigestAlgorithm::kSha256, s); };
  auto answer = [&](const char* nc) {
    const std::string ha1 = sha("admin:" + c["realm"] + ":pw");
    const std::string ha2 = sha("POST:" + uri);
    return "Digest username=\"admin\", realm=\"" + c["realm"] + "\", nonce=\"" + c["nonce"] + "\", uri=\"" + uri +
           "\", algorithm=SHA-256, qop=auth, nc=" + nc + ", cnonce=\"c\", response=\"" +
           sha(ha1 + ":" + c["nonce"] + ":" + nc + ":c:auth:" + ha2) + "\"";
  };
  using O = DigestAuthenticator::Outcome;
  EXPECT_EQ(auth.Check(answer("00000001"), "POST", uri, 101.0), O::kOk);
  EXPECT_EQ(auth.Check(answer("00000001"), "POST", uri, 101.0), O::kReplay);
  EXPECT_EQ(auth.Check(answer("00000003"), "POST", uri, 101.0), O::kOk);
  EXPECT_EQ(auth.Check(answer("00000002"), "POST", uri, 101.0), O::kReplay);
  // An MD5 answer to a SHA-256 challenge is not accepted.
  EXPECT_EQ(auth.Check(Answer(challenge, "admin", "pw", "POST", uri), "POST", uri, 101.0), O::kMalformed);
  // Two challenges in the same millisecond carry different nonces.
  EXPECT_NE(auth.Challenge(200.0), auth.Challenge(200.0));
}

}  // namespace
}  // namespace plantshadow
