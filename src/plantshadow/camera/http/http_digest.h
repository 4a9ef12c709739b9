// Client side of HTTP Digest access authentication (RFC 7616), computed here
// rather than by libcurl: libcurl's CURLAUTH_DIGEST first sends a request
// without its body (Content-Length 0) to draw the challenge, and real cameras
// answer that probe with 400 or 500 instead of 401. With this the first request
// goes with its body, the 401 challenge is answered on a real request, and the
// nonce is kept for the requests after it.
//
//   H        = MD5 or SHA-256 (lower-case hex; from OpenSSL's EVP)
//   A1       = username ":" realm ":" password
//            ( "-sess": H(username ":" realm ":" password) ":" nonce ":" cnonce )
//   A2       = method ":" request-uri     (qop=auth, or no qop)
//            = method ":" request-uri ":" H(entity-body)   (qop=auth-int)
//   response = H( H(A1) ":" nonce ":" nc ":" cnonce ":" qop ":" H(A2) )
//            = H( H(A1) ":" nonce ":" H(A2) )  (RFC 2069, a challenge without qop)
// nc is the number of requests sent with this nonce, 8 hex digits (00000001 first).
// userhash=true sends username = H(username ":" realm). A username that cannot be a
// quoted-string's plain ASCII is sent as username*=UTF-8''... (RFC 7616 3.4.4,
// RFC 8187). Not supported: a challenge whose only algorithms are outside
// MD5/SHA-256(-sess) (e.g. SHA-512-256), which is an error naming them.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "plantshadow/core/error.h"

namespace plantshadow {

enum class DigestAlgorithm { kMd5, kMd5Sess, kSha256, kSha256Sess };

// The name as it appears in a challenge ("MD5", "SHA-256-sess", ...).
const char* DigestAlgorithmName(DigestAlgorithm algorithm);
// H(text) as lower-case hex for the algorithm's hash (MD5 or SHA-256).
std::string DigestHashHex(DigestAlgorithm algorithm, std::string_view text);

struct DigestChallenge {
  std::string realm;
  std::string nonce;
  std::optional<std::string> opaque;
  DigestAlgorithm algorithm = DigestAlgorithm::kMd5;
  bool qop_auth = false;      // "auth" offered
  bool qop_auth_int = false;  // "auth-int" offered
  bool stale = false;
  bool userhash = false;
};

// One WWW-Authenticate header value may hold several challenges
// ("Basic realm=x, Digest realm=..."). Returns the auth schemes found in it and,
// for every Digest challenge with a supported algorithm, the parsed challenge.
struct AuthenticateHeaders {
  std::vector<std::string> schemes;  // lower case, in order ("basic", "digest")
  std::vector<DigestChallenge> digest;
  std::vector<std::string> unsupported_algorithms;
};
// Parses every value (one per WWW-Authenticate header line). Linear in the length.
AuthenticateHeaders ParseWwwAuthenticate(const std::vector<std::string>& values);
// The strongest supported Digest challenge (SHA-256 over MD5; qop=auth offered
// preferred), or nullopt.
std::optional<DigestChallenge> ChooseDigestChallenge(const AuthenticateHeaders& headers);

// What one request contributes to its Authorization header.
struct DigestRequest {
  std::string method;  // "GET", "POST"
  std::string uri;     // the request target, "/onvif/ptz_service" or "/a?b=c"
  std::string_view body;
  std::uint32_t nc = 1;
  std::string cnonce;
};

// The response value (the formula above). qop: "auth" when offered, else
// "auth-int" when that is offered, else none.
std::string DigestResponse(const DigestChallenge& challenge, const std::string& user,
                           const std::string& password, const DigestRequest& request);
// The whole Authorization header value: `Digest username="...", ...`.
std::string DigestAuthorization(const DigestChallenge& challenge, const std::string& user,
                                const std::string& password, const DigestRequest& request);

// A challenge kept between requests (one camera, one protection space): each
// request gets the next nc and a fresh cnonce.
class DigestSession {
 public:
  bool has_challenge() const { return challenge_.has_value(); }
  const std::optional<DigestChallenge>& challenge() const { return challenge_; }
  // A new challenge (a 401, or stale=true): nc starts over.
  void Reset(DigestChallenge challenge);
  void Clear() { challenge_.reset(); }
  // Authorization header value for the next request; needs has_challenge().
  std::string Authorize(const std::string& user, const std::string& password, const std::string& method,
                        const std::string& uri, std::string_view body);
  std::uint32_t last_nc() const { return nc_; }

 private:
  std::optional<DigestChallenge> challenge_;
  std::uint32_t nc_ = 0;
};

// The request target of an absolute URL ("http://h:1/p?q#f" -> "/p?q"; "/" if none).
std::string RequestTarget(std::string_view url);
// "scheme://authority" of an absolute URL, lower-cased scheme and host.
std::string UrlOrigin(std::string_view url);

}  // namespace plantshadow
