// WS-Security UsernameToken (OASIS Web Services Security UsernameToken Profile 1.0,
// section 3.1, as the ONVIF Core Specification 5.12 requires) and the hash and
// encoding primitives around it, from OpenSSL's libcrypto.
//
//   PasswordDigest = Base64( SHA-1( nonce ‖ created ‖ password ) )
// where nonce is the raw nonce bytes (sent Base64-encoded in <wsse:Nonce>) and
// created the UTC time text sent in <wsu:Created> (e.g. 2026-12-12T12:00:00.000Z).
#pragma once

#include <string>
#include <string_view>

#include "plantshadow/core/error.h"

namespace plantshadow {

std::string Base64Encode(std::string_view bytes);
Result<std::string> Base64Decode(std::string_view text);
std::string Sha1(std::string_view bytes);          // 20 raw bytes
std::string Md5Hex(std::string_view bytes);        // 32 lower-case hex digits
std::string RandomBytes(int n);                    // cryptographically random
std::string RandomHex(int n_bytes);

std::string WsPasswordDigest(std::string_view nonce_bytes, std::string_view created, std::string_view password);

// "YYYY-MM-DDTHH:MM:SS.mmmZ" for seconds since the Unix epoch (UTC).
std::string XsdDateTimeUtc(double unix_seconds);
// Parses xsd:dateTime in UTC ("Z" or no zone; fractional seconds allowed).
Result<double> ParseXsdDateTimeUtc(std::string_view text);

// The <wsse:Security> header element (SOAP 1.2) with a fresh nonce; created =
// XsdDateTimeUtc(now_unix_seconds) (the camera's clock: the caller adds the offset).
std::string WsSecurityHeader(const std::string& user, const std::string& password, double now_unix_seconds);

}  // namespace plantshadow
