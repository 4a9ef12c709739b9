// Server side of HTTP Digest access authentication (RFC 7616 with MD5 or SHA-256,
// and RFC 2617's qop="auth" and legacy no-qop forms), for the protocol emulator.
// cpp-httplib has no Digest server support, so this is our own (the hash from
// camera/http's DigestHashHex; the formulas written out here once more).
//
//   HA1 = H(username ":" realm ":" password)
//   HA2 = H(method ":" digest-uri)
//   response = H(HA1 ":" nonce ":" nc ":" cnonce ":" qop ":" HA2)   (qop=auth)
//            = H(HA1 ":" nonce ":" HA2)                              (no qop)
// Nonces: hex(issue time) ":" serial ":" MD5(time ":" serial ":" secret), valid
// for nonce_lifetime_s; an expired but otherwise correct nonce is answered with
// stale=true. With qop=auth each nonce's nc must grow (a repeated or smaller nc is
// a replay: refused); the table is bounded (cleared at 4096 nonces). The
// digest-uri must equal the request target. Not implemented: auth-int, -sess.
#pragma once

#include <atomic>
#include <map>
#include <mutex>
#include <string>

namespace plantshadow {

class DigestAuthenticator {
 public:
  // algorithm: "MD5" or "SHA-256".
  DigestAuthenticator(std::string realm, std::string user, std::string password, double nonce_lifetime_s = 300,
                      std::string algorithm = "MD5");

  // The WWW-Authenticate header value for a 401.
  std::string Challenge(double now_s, bool stale = false) const;

  enum class Outcome { kOk, kMissing, kWrongCredentials, kStale, kMalformed, kReplay };
  // Thread-safe; an accepted nc is remembered for its nonce.
  Outcome Check(const std::string& authorization_header, const std::string& method, const std::string& target,
                double now_s);

  const std::string& realm() const { return realm_; }
  const std::string& user() const { return user_; }

 private:
  std::string MakeNonce(double now_s) const;
  std::string realm_;
  std::string user_;
  std::string password_;
  std::string Hash(const std::string& text) const;
  std::string secret_;
  double nonce_lifetime_s_;
  std::string algorithm_;
  mutable std::atomic<unsigned long> serial_{0};
  std::mutex nc_mutex_;
  std::map<std::string, unsigned long> last_nc_;  // per nonce
};

// Parses 'Digest a="b", c=d' parameters (quoted-string escapes honoured).
std::map<std::string, std::string> ParseDigestParams(const std::string& header);

}  // namespace plantshadow
