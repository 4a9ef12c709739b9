#include "plantshadow/camera/emulator/digest_auth.h"

#include <cctype>
#include <cmath>
#include <cstdio>

#include "plantshadow/camera/http/http_digest.h"
#include "plantshadow/camera/onvif/ws_security.h"
#include "plantshadow/core/error.h"

namespace plantshadow {

std::map<std::string, std::string> ParseDigestParams(const std::string& header) {
  std::map<std::string, std::string> out;
  std::size_t i = 0;
  // Skip the scheme.
  while (i < header.size() && !std::isspace(static_cast<unsigned char>(header[i]))) ++i;
  while (i < header.size()) {
    while (i < header.size() && (std::isspace(static_cast<unsigned char>(header[i])) || header[i] == ',')) ++i;
    std::size_t key_start = i;
    while (i < header.size() && header[i] != '=' && header[i] != ',') ++i;
    std::string key = header.substr(key_start, i - key_start);
    while (!key.empty() && std::isspace(static_cast<unsigned char>(key.back()))) key.pop_back();
    if (i >= header.size() || header[i] != '=') continue;
    ++i;
    std::string value;
    if (i < header.size() && header[i] == '"') {
      ++i;
      while (i < header.size() && header[i] != '"') {
        if (header[i] == '\\' && i + 1 < header.size()) ++i;
        value.push_back(header[i++]);
      }
      ++i;
    } else {
      while (i < header.size() && header[i] != ',') value.push_back(header[i++]);
      while (!value.empty() && std::isspace(static_cast<unsigned char>(value.back()))) value.pop_back();
    }
    for (char& c : key) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (!key.empty()) out[key] = value;
  }
  return out;
}

DigestAuthenticator::DigestAuthenticator(std::string realm, std::string user, std::string password,
                                         double nonce_lifetime_s, std::string algorithm)
    : realm_(std::move(realm)),
      user_(std::move(user)),
      password_(std::move(password)),
      secret_(RandomHex(16)),
      nonce_lifetime_s_(nonce_lifetime_s),
      algorithm_(std::move(algorithm)) {
  PS_CHECK(algorithm_ == "MD5" || algorithm_ == "SHA-256", "Digest algorithm must be MD5 or SHA-256");
}

std::string DigestAuthenticator::Hash(const std::string& text) const {
  return DigestHashHex(algorithm_ == "MD5" ? DigestAlgorithm::kMd5 : DigestAlgorithm::kSha256, text);
}

std::string DigestAuthenticator::MakeNonce(double now_s) const {
  char stamp[64];
  // The serial keeps two challenges within one millisecond apart (each has its own nc).
  std::snprintf(stamp, sizeof(stamp), "%llx:%lx", static_cast<unsigned long long>(std::llround(now_s * 1000.0)),
                ++serial_);
  return std::string(stamp) + ":" + Md5Hex(std::string(stamp) + ":" + secret_);
}

std::string DigestAuthenticator::Challenge(double now_s, bool stale) const {
  return "Digest realm=\"" + realm_ + "\", qop=\"auth\", algorithm=" + algorithm_ + ", nonce=\"" + MakeNonce(now_s) +
         "\", opaque=\"" + Md5Hex(realm_) + "\"" + (stale ? ", stale=true" : "");
}

DigestAuthenticator::Outcome DigestAuthenticator::Check(const std::string& authorization_header,
                                                        const std::string& method, const std::string& target,
                                                        double now_s) {
  if (authorization_header.empty()) return Outcome::kMissing;
  if (authorization_header.size() < 7 ||
      !(authorization_header.compare(0, 7, "Digest ") == 0 || authorization_header.compare(0, 7, "digest ") == 0)) {
    return Outcome::kMissing;
  }
  auto p = ParseDigestParams(authorization_header);
  const std::string& nonce = p["nonce"];
  const std::size_t colon = nonce.rfind(':');
  if (p["username"].empty() || nonce.empty() || p["response"].empty() || p["uri"].empty() ||
      colon == std::string::npos) {
    return Outcome::kMalformed;
  }
  const std::string stamp = nonce.substr(0, colon);  // "time:serial"
  if (Md5Hex(stamp + ":" + secret_) != nonce.substr(colon + 1)) return Outcome::kWrongCredentials;
  if (p["uri"] != target) return Outcome::kMalformed;
  std::string algorithm = p["algorithm"].empty() ? "MD5" : p["algorithm"];
  for (char& c : algorithm) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (algorithm != algorithm_) return Outcome::kMalformed;
  const std::string ha1 = Hash(user_ + ":" + realm_ + ":" + password_);
  const std::string ha2 = Hash(method + ":" + p["uri"]);
  std::string expected;
  if (p["qop"].empty()) {
    expected = Hash(ha1 + ":" + nonce + ":" + ha2);
  } else if (p["qop"] == "auth") {
    expected = Hash(ha1 + ":" + nonce + ":" + p["nc"] + ":" + p["cnonce"] + ":auth:" + ha2);
  } else {
    return Outcome::kMalformed;
  }
  if (p["username"] != user_ || p["realm"] != realm_ || p["response"] != expected) return Outcome::kWrongCredentials;
  const double issued_ms = static_cast<double>(std::strtoull(stamp.c_str(), nullptr, 16));
  if (now_s * 1000.0 - issued_ms > nonce_lifetime_s_ * 1000.0) return Outcome::kStale;
  if (p["qop"].empty()) return Outcome::kOk;
  const unsigned long nc = std::strtoul(p["nc"].c_str(), nullptr, 16);
  std::lock_guard<std::mutex> lock(nc_mutex_);
  if (last_nc_.size() >= 4096) last_nc_.clear();
  unsigned long& last = last_nc_[nonce];
  if (nc <= last) return Outcome::kReplay;
  last = nc;
  return Outcome::kOk;
}

}  // namespace plantshadow
