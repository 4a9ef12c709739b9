#include "plantshadow/camera/http/http_digest.h"

#include <openssl/evp.h>
#include <openssl/rand.h>

#include <cctype>
#include <cstdio>
#include <map>

#include "plantshadow/core/ascii.h"

namespace plantshadow {
namespace {

std::optional<DigestAlgorithm> AlgorithmFromName(const std::string& name) {
  const std::string n = AsciiLower(name);
  if (n.empty() || n == "md5") return DigestAlgorithm::kMd5;
  if (n == "md5-sess") return DigestAlgorithm::kMd5Sess;
  if (n == "sha-256") return DigestAlgorithm::kSha256;
  if (n == "sha-256-sess") return DigestAlgorithm::kSha256Sess;
  return std::nullopt;
}

bool IsSha256(DigestAlgorithm a) {
  return a == DigestAlgorithm::kSha256 || a == DigestAlgorithm::kSha256Sess;
}
bool IsSess(DigestAlgorithm a) { return a == DigestAlgorithm::kMd5Sess || a == DigestAlgorithm::kSha256Sess; }

// One challenge of a WWW-Authenticate value: its scheme and auth-params.
struct RawChallenge {
  std::string scheme;
  std::map<std::string, std::string> params;
};

// auth-param value: a token or a quoted-string (backslash escapes), from `i`.
std::string ReadParamValue(std::string_view s, std::size_t& i) {
  std::string value;
  if (i < s.size() && s[i] == '"') {
    for (++i; i < s.size() && s[i] != '"'; ++i) {
      if (s[i] == '\\' && i + 1 < s.size()) ++i;
      value.push_back(s[i]);
    }
    if (i < s.size()) ++i;  // the closing quote
    return value;
  }
  while (i < s.size() && s[i] != ',' && !IsAsciiSpace(s[i])) value.push_back(s[i++]);
  return value;
}

// RFC 7235 section 4.1: challenge = auth-scheme [ 1*SP #auth-param ], several
// separated by commas. A token followed by "=" is a parameter, else a new scheme.
void SplitChallenges(std::string_view s, std::vector<RawChallenge>& out) {
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (IsAsciiSpace(s[i]) || s[i] == ',')) ++i;
    const std::size_t start = i;
    while (i < s.size() && !IsAsciiSpace(s[i]) && s[i] != '=' && s[i] != ',') ++i;
    const std::string token = AsciiLower(s.substr(start, i - start));
    if (token.empty()) {
      if (i < s.size()) ++i;  // a stray '=': skip it
      continue;
    }
    std::size_t j = i;
    while (j < s.size() && IsAsciiSpace(s[j])) ++j;
    if (j < s.size() && s[j] == '=' && !out.empty()) {
      i = j + 1;
      while (i < s.size() && IsAsciiSpace(s[i])) ++i;
      out.back().params[token] = ReadParamValue(s, i);
    } else {
      out.push_back({token, {}});
    }
  }
}

std::string Hex8(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%08x", v);
  return buf;
}

std::string RandomCnonce() {
  unsigned char bytes[16];
  PS_CHECK(RAND_bytes(bytes, sizeof(bytes)) == 1, "OpenSSL RAND_bytes failed");
  std::string out;
  char buf[3];
  for (unsigned char b : bytes) {
    std::snprintf(buf, sizeof(buf), "%02x", b);
    out += buf;
  }
  return out;
}

// The quoted-string form of `s` (RFC 7230 3.2.6).
std::string Quoted(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out.push_back('\\');
    out.push_back(c);
  }
  return out + "\"";
}

// RFC 8187 ext-value: UTF-8'' and percent-encoding outside attr-char.
std::string ExtValue(std::string_view s) {
  static const char* const kHex = "0123456789ABCDEF";
  std::string out = "UTF-8''";
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (std::isalnum(c) || std::string_view("!#$&+-.^_`|~").find(ch) != std::string_view::npos) {
      out.push_back(ch);
    } else {
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

bool NeedsExtValue(std::string_view user) {
  for (char ch : user) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c >= 0x7f) return true;
  }
  return false;
}

const char* QopFor(const DigestChallenge& c) {
  if (c.qop_auth) return "auth";
  if (c.qop_auth_int) return "auth-int";
  return nullptr;
}

}  // namespace

const char* DigestAlgorithmName(DigestAlgorithm algorithm) {
  switch (algorithm) {
    case DigestAlgorithm::kMd5:
      return "MD5";
    case DigestAlgorithm::kMd5Sess:
      return "MD5-sess";
    case DigestAlgorithm::kSha256:
      return "SHA-256";
    case DigestAlgorithm::kSha256Sess:
      return "SHA-256-sess";
  }
  return "MD5";
}

std::string DigestHashHex(DigestAlgorithm algorithm, std::string_view text) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  const EVP_MD* md = IsSha256(algorithm) ? EVP_sha256() : EVP_md5();
  PS_CHECK(EVP_Digest(text.data(), text.size(), digest, &len, md, nullptr) == 1, "OpenSSL EVP_Digest failed");
  static const char* const kHex = "0123456789abcdef";
  std::string out;
  out.reserve(2 * len);
  for (unsigned int k = 0; k < len; ++k) {
    out += kHex[digest[k] >> 4];
    out += kHex[digest[k] & 15];
  }
  return out;
}

AuthenticateHeaders ParseWwwAuthenticate(const std::vector<std::string>& values) {
  AuthenticateHeaders out;
  std::vector<RawChallenge> raw;
  for (const std::string& v : values) SplitChallenges(v, raw);
  for (RawChallenge& r : raw) {
    out.schemes.push_back(r.scheme);
    if (r.scheme != "digest") continue;
    const auto algorithm = AlgorithmFromName(r.params["algorithm"]);
    if (!algorithm) {
      out.unsupported_algorithms.push_back(r.params["algorithm"]);
      continue;
    }
    if (r.params["nonce"].empty()) continue;  // not answerable
    DigestChallenge c;
    c.realm = r.params["realm"];
    c.nonce = r.params["nonce"];
    if (r.params.count("opaque") != 0) c.opaque = r.params["opaque"];
    c.algorithm = *algorithm;
    // qop is a quoted, comma-separated list ("auth,auth-int").
    const std::string qop = AsciiLower(r.params["qop"]);
    std::size_t at = 0;
    while (at <= qop.size()) {
      std::size_t end = qop.find(',', at);
      if (end == std::string::npos) end = qop.size();
      const std::string_view item = TrimAsciiSpace(std::string_view(qop).substr(at, end - at));
      if (item == "auth") c.qop_auth = true;
      if (item == "auth-int") c.qop_auth_int = true;
      at = end + 1;
    }
    c.stale = AsciiLower(r.params["stale"]) == "true";
    c.userhash = AsciiLower(r.params["userhash"]) == "true";
    out.digest.push_back(std::move(c));
  }
  return out;
}

std::optional<DigestChallenge> ChooseDigestChallenge(const AuthenticateHeaders& headers) {
  std::optional<DigestChallenge> best;
  auto rank = [](const DigestChallenge& c) {
    return (IsSha256(c.algorithm) ? 4 : 0) + (c.qop_auth ? 2 : 0) + (c.qop_auth_int ? 1 : 0);
  };
  for (const DigestChallenge& c : headers.digest) {
    if (!best || rank(c) > rank(*best)) best = c;
  }
  return best;
}

std::string DigestResponse(const DigestChallenge& challenge, const std::string& user,
                           const std::string& password, const DigestRequest& request) {
  const DigestAlgorithm alg = challenge.algorithm;
  const std::string nc = Hex8(request.nc);
  std::string ha1 = DigestHashHex(alg, user + ":" + challenge.realm + ":" + password);
  if (IsSess(alg)) ha1 = DigestHashHex(alg, ha1 + ":" + challenge.nonce + ":" + request.cnonce);
  const char* qop = QopFor(challenge);
  std::string a2 = request.method + ":" + request.uri;
  if (qop != nullptr && std::string_view(qop) == "auth-int") a2 += ":" + DigestHashHex(alg, request.body);
  const std::string ha2 = DigestHashHex(alg, a2);
  if (qop == nullptr) return DigestHashHex(alg, ha1 + ":" + challenge.nonce + ":" + ha2);
  return DigestHashHex(alg,
                       ha1 + ":" + challenge.nonce + ":" + nc + ":" + request.cnonce + ":" + qop + ":" + ha2);
}

std::string DigestAuthorization(const DigestChallenge& challenge, const std::string& user,
                                const std::string& password, const DigestRequest& request) {
  std::string out = "Digest ";
  if (challenge.userhash) {
    out += "username=" + Quoted(DigestHashHex(challenge.algorithm, user + ":" + challenge.realm));
  } else if (NeedsExtValue(user)) {
    out += "username*=" + ExtValue(user);
  } else {
    out += "username=" + Quoted(user);
  }
  out += ", realm=" + Quoted(challenge.realm) + ", uri=" + Quoted(request.uri) +
         ", algorithm=" + DigestAlgorithmName(challenge.algorithm) + ", nonce=" + Quoted(challenge.nonce);
  if (const char* qop = QopFor(challenge)) {
    out += ", nc=" + Hex8(request.nc) + ", cnonce=" + Quoted(request.cnonce) + ", qop=" + qop;
  }
  out += ", response=" + Quoted(DigestResponse(challenge, user, password, request));
  if (challenge.opaque) out += ", opaque=" + Quoted(*challenge.opaque);
  if (challenge.userhash) out += ", userhash=true";
  return out;
}

void DigestSession::Reset(DigestChallenge challenge) {
  challenge_ = std::move(challenge);
  nc_ = 0;
}

std::string DigestSession::Authorize(const std::string& user, const std::string& password,
                                     const std::string& method, const std::string& uri,
                                     std::string_view body) {
  DigestRequest request{method, uri, body, ++nc_, RandomCnonce()};
  return DigestAuthorization(*challenge_, user, password, request);
}

std::string RequestTarget(std::string_view url) {
  std::size_t at = url.find("://");
  at = at == std::string_view::npos ? 0 : at + 3;
  const std::size_t path = url.find_first_of("/?#", at);
  if (path == std::string_view::npos || url[path] == '#') return "/";
  std::string target(url.substr(path, url.find('#', path) - path));
  if (target[0] == '?') target.insert(target.begin(), '/');
  return target;
}

std::string UrlOrigin(std::string_view url) {
  std::size_t at = url.find("://");
  at = at == std::string_view::npos ? 0 : at + 3;
  const std::size_t end = url.find_first_of("/?#", at);
  return AsciiLower(url.substr(0, end == std::string_view::npos ? url.size() : end));
}

}  // namespace plantshadow
