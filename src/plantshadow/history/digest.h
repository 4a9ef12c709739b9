// Digest: Sha256Hex(bytes) = the SHA-256 (FIPS 180-4) of `bytes` as 64 lower-case
// hex digits, computed with OpenSSL's EVP interface. Used to name the version of
// a plant file and of every exported file a capture wrote.
#pragma once

#include <string>
#include <string_view>

namespace plantshadow {

std::string Sha256Hex(std::string_view bytes);

}  // namespace plantshadow
