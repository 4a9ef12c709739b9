#include "plantshadow/camera/http/http_digest.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

namespace plantshadow {
namespace {

// RFC 7616 section 3.9.1: the same request answered with SHA-256 and with MD5.
constexpr const char* kRfcChallenges[] = {
    "Digest realm=\"http-auth@example.org\", qop=\"auth, auth-int\", algorithm=SHA-256, "
    "nonce=\"7ypf/xlj9XXwfDPEoM4URrv/xwf94BcCAzFZH4GiTo0v\", "
    "opaque=\"FQhe/qaU925kfnzjCev0ciny7QMkPqMAFRtzCUYo5tdS\"",
    "Digest realm=\"http-auth@example.org\", qop=\"auth, auth-int\", algorithm=MD5, "
    "nonce=\"7ypf/xlj9XXwfDPEoM4URrv/xwf94BcCAzFZH4GiTo0v\", "
    "opaque=\"FQhe/qaU925kfnzjCev0ciny7QMkPqMAFRtzCUYo5tdS\""};
constexpr const char* kRfcCnonce = "f2/wE4q74E6zIJEtWaHKaf5wv/H5QzzpXusqGemxURZJ";

DigestChallenge RfcChallenge(int which) {
  const auto parsed = ParseWwwAuthenticate({kRfcChallenges[which]});
  EXPECT_EQ(parsed.digest.size(), 1u);
  return parsed.digest.at(0);
}

TEST(HttpDigest, RfcWorkedExampleWithSha256AndMd5) {
  const DigestChallenge sha = RfcChallenge(0);
  EXPECT_EQ(sha.algorithm, DigestAlgorithm::kSha256);
  EXPECT_EQ(sha.realm, "http-auth@example.org");
  EXPECT_EQ(sha.nonce, "7ypf/xlj9XXwfDPEoM4URrv/xwf94BcCAzFZH4GiTo0v");
  EXPECT_EQ(sha.opaque.value_or(""), "FQhe/qaU925kfnzjCev0ciny7QMkPqMAFRtzCUYo5tdS");
  EXPECT_TRUE(sha.qop_auth);
  EXPECT_TRUE(sha.qop_auth_int);
  EXPECT_FALSE(sha.stale);
  const DigestRequest request{"GET", "/dir/index.html", "", 1, kRfcCnonce};
  // The responses printed in RFC 7616 section 3.9.1.
  EXPECT_EQ(DigestResponse(sha, "Mufasa", "Circle of Life", request),
            "753927fa0e85d155564e2e272a28d1802ca10daf4496794697cf8db5856cb6c1");
  const DigestChallenge md5 = RfcChallenge(1);
  EXPECT_EQ(md5.algorithm, DigestAlgorithm::kMd5);
  EXPECT_EQ(DigestResponse(md5, "Mufasa", "Circle of Life", request), "8ca523f5e9506fed4657c9700eebdbec");
  // The header as the RFC's example request shows it (field order aside).
  const std::string header = DigestAuthorization(sha, "Mufasa", "Circle of Life", request);
  EXPECT_EQ(header,
            "Digest username=\"Mufasa\", realm=\"http-auth@example.org\", uri=\"/dir/index.html\", "
            "algorithm=SHA-256, nonce=\"7ypf/xlj9XXwfDPEoM4URrv/xwf94BcCAzFZH4GiTo0v\", nc=00000001, "
            "cnonce=\"f2/wE4q74E6zIJEtWaHKaf5wv/H5QzzpXusqGemxURZJ\", qop=auth, "
            "response=\"753927fa0e85d155564e2e272a28d1802ca10daf4496794697cf8db5856cb6c1\", "
            "opaque=\"FQhe/qaU925kfnzjCev0ciny7QMkPqMAFRtzCUYo5tdS\"");
}

TEST(HttpDigest, Rfc2617ExampleAndTheOtherForms) {
  // RFC 2617 section 3.5.
  const auto parsed =
      ParseWwwAuthenticate({"Digest realm=\"testrealm@host.com\", qop=\"auth,auth-int\", "
                            "nonce=\"dcd98b7102dd2f0e8b11d0f600bfb0c093\", "
                            "opaque=\"5ccc069c403ebaf9f0171e9517f40e41\""});
  ASSERT_EQ(parsed.digest.size(), 1u);
  EXPECT_EQ(DigestResponse(parsed.digest[0], "Mufasa", "Circle Of Life",
                           {"GET", "/dir/index.html", "", 1, "0a4f113b"}),
            "6629fae49393a05397450978507c4ef1");
  // Values computed with Python's hashlib from the formulas of RFC 7616 3.4.
  DigestChallenge c = RfcChallenge(1);
  c.algorithm = DigestAlgorithm::kMd5Sess;
  EXPECT_EQ(DigestResponse(c, "Mufasa", "Circle of Life", {"GET", "/dir/index.html", "", 2, kRfcCnonce}),
            "6914b51e16f9459d9abc967ad41c4599");
  c = RfcChallenge(0);
  c.qop_auth = false;  // only auth-int offered: the body's hash is in A2
  EXPECT_EQ(DigestResponse(c, "Mufasa", "Circle of Life",
                           {"POST", "/onvif/ptz_service", "<s:Envelope/>", 1, kRfcCnonce}),
            "3708d22ce9ad87d8d866e8d1f0a180115d0ac2c685dfc2c88c0cb2f279a469a5");
  c = RfcChallenge(1);
  c.qop_auth = c.qop_auth_int = false;  // RFC 2069: no qop, no nc/cnonce
  EXPECT_EQ(DigestResponse(c, "Mufasa", "Circle of Life", {"GET", "/dir/index.html", "", 1, kRfcCnonce}),
            "7b2cc3b30e75b4777ea31027084363fd");
  const std::string legacy =
      DigestAuthorization(c, "Mufasa", "Circle of Life", {"GET", "/dir/index.html", "", 1, "x"});
  EXPECT_EQ(legacy.find("nc="), std::string::npos);
  EXPECT_EQ(legacy.find("qop="), std::string::npos);
  c = RfcChallenge(0);
  c.userhash = true;
  const std::string hashed = DigestAuthorization(c, "Mufasa", "Circle of Life", {"GET", "/", "", 1, "x"});
  EXPECT_NE(hashed.find("username=\"a947aad205e80e429958a387394944c6b496301e79f89d35a4cc23b6ee12b5b6\""),
            std::string::npos)
      << hashed;
  EXPECT_NE(hashed.find("userhash=true"), std::string::npos);
  // A user name outside plain ASCII goes as username* (RFC 8187); quotes are escaped.
  EXPECT_NE(DigestAuthorization(RfcChallenge(1), "J\xc3\xa4s\xc3\xb8n", "pw", {"GET", "/", "", 1, "x"})
                .find("username*=UTF-8''J%C3%A4s%C3%B8n"),
            std::string::npos);
  EXPECT_NE(DigestAuthorization(RfcChallenge(1), "a\"b", "pw", {"GET", "/", "", 1, "x"})
                .find("username=\"a\\\"b\""),
            std::string::npos);
}

TEST(HttpDigest, ParsesSeveralChallengesAndPicksTheStrongest) {
  // One header with two challenges, and a second header line: SHA-256 wins.
  const auto parsed = ParseWwwAuthenticate(
      {"Basic realm=\"cam\", Digest realm=\"cam\", nonce=\"n1\", qop=\"auth\", algorithm=MD5",
       "Digest realm=\"cam\", nonce=\"n2\", qop=auth, algorithm=\"SHA-256\", stale=TRUE",
       "Digest realm=\"cam\", nonce=\"n3\", algorithm=SHA-512-256"});
  EXPECT_EQ(parsed.schemes, (std::vector<std::string>{"basic", "digest", "digest", "digest"}));
  ASSERT_EQ(parsed.digest.size(), 2u);
  EXPECT_EQ(parsed.unsupported_algorithms, std::vector<std::string>{"SHA-512-256"});
  const auto best = ChooseDigestChallenge(parsed);
  ASSERT_TRUE(best.has_value());
  EXPECT_EQ(best->nonce, "n2");
  EXPECT_TRUE(best->stale);
  EXPECT_TRUE(best->qop_auth);
  // Escapes in a quoted-string; a challenge without a nonce cannot be answered.
  const auto escaped =
      ParseWwwAuthenticate({"Digest realm=\"a \\\"b\\\" c\", nonce=\"x,y\"", "Digest realm=\"r\""});
  ASSERT_EQ(escaped.digest.size(), 1u);
  EXPECT_EQ(escaped.digest[0].realm, "a \"b\" c");
  EXPECT_EQ(escaped.digest[0].nonce, "x,y");
  EXPECT_FALSE(ChooseDigestChallenge(ParseWwwAuthenticate({"Basic realm=\"x\""})).has_value());
  // Linear on a hostile length (no backtracking).
  const auto long_one = ParseWwwAuthenticate({"Digest realm=\"" + std::string(1 << 20, 'a')});
  EXPECT_TRUE(long_one.digest.empty());
}

TEST(HttpDigest, SessionCountsNcAndDrawsAFreshCnonceEachRequest) {
  DigestSession session;
  EXPECT_FALSE(session.has_challenge());
  session.Reset(RfcChallenge(0));
  const std::string first = session.Authorize("u", "p", "POST", "/onvif/device_service", "<a/>");
  const std::string second = session.Authorize("u", "p", "POST", "/onvif/device_service", "<a/>");
  EXPECT_NE(first.find("nc=00000001"), std::string::npos);
  EXPECT_NE(second.find("nc=00000002"), std::string::npos);
  auto cnonce = [](const std::string& h) {
    const auto at = h.find("cnonce=\"") + 8;
    return h.substr(at, h.find('"', at) - at);
  };
  EXPECT_EQ(cnonce(first).size(), 32u);
  EXPECT_NE(cnonce(first), cnonce(second));
  session.Reset(RfcChallenge(1));  // a stale nonce replaced: nc starts over
  EXPECT_NE(session.Authorize("u", "p", "GET", "/", "").find("nc=00000001"), std::string::npos);
  EXPECT_EQ(session.last_nc(), 1u);
}

TEST(HttpDigest, RequestTargetsAndOrigins) {
  EXPECT_EQ(RequestTarget("http://h:80/onvif/device_service"), "/onvif/device_service");
  EXPECT_EQ(RequestTarget("http://h/axis-cgi/com/ptz.cgi?query=position#x"),
            "/axis-cgi/com/ptz.cgi?query=position");
  EXPECT_EQ(RequestTarget("http://h:8080"), "/");
  EXPECT_EQ(RequestTarget("http://h?a=b"), "/?a=b");
  EXPECT_EQ(UrlOrigin("HTTP://Cam.Local:8080/x?y"), "http://cam.local:8080");
  EXPECT_EQ(UrlOrigin("http://h"), "http://h");
  EXPECT_EQ(DigestHashHex(DigestAlgorithm::kMd5, ""), "d41d8cd98f00b204e9800998ecf8427e");
  EXPECT_EQ(DigestHashHex(DigestAlgorithm::kSha256, "abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

// A camera's WWW-Authenticate is remote input: 3000 mutants (bytes flipped, cut,
// duplicated, quotes and commas inserted; fixed seed) parse without a crash or a
// hang, and whatever challenge is chosen gives a well-formed Authorization.
TEST(HttpDigest, MutatedChallengesNeverCrash) {
  const std::vector<std::string> seeds = {
      kRfcChallenges[0], kRfcChallenges[1],
      "Basic realm=\"cam\", Digest realm=\"cam\", nonce=\"n\", qop=auth, stale=true",
      "Digest realm=\"a \\\"b\\\"\", nonce=x, algorithm=SHA-256-sess, userhash=true"};
  std::mt19937 rng(20261217);
  int chosen = 0;
  for (int k = 0; k < 3000; ++k) {
    std::string m = seeds[static_cast<std::size_t>(k) % seeds.size()];
    const int edits = 1 + static_cast<int>(rng() % 8);
    for (int e = 0; e < edits && !m.empty(); ++e) {
      const std::size_t at = rng() % m.size();
      switch (rng() % 5) {
        case 0:
          m[at] = static_cast<char>(rng() % 256);
          break;
        case 1:
          m.erase(at, 1 + rng() % 8);
          break;
        case 2:
          m.insert(at, m.substr(at, rng() % 40));
          break;
        case 3:
          m.insert(at, 1, "\",=\\ "[rng() % 5]);
          break;
        default:
          m.resize(at);
          break;
      }
    }
    const AuthenticateHeaders parsed = ParseWwwAuthenticate({m});
    if (const auto c = ChooseDigestChallenge(parsed)) {
      ++chosen;
      const std::string header = DigestAuthorization(*c, "u", "p", {"POST", "/x", "<b/>", 1, "cn"});
      EXPECT_EQ(header.rfind("Digest ", 0), 0u);
      EXPECT_NE(header.find("response=\""), std::string::npos);
    }
  }
  EXPECT_GT(chosen, 300) << "the mutants hardly ever kept a challenge: the test says little";
}

}  // namespace
}  // namespace plantshadow
