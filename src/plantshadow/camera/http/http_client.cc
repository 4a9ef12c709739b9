#include "plantshadow/camera/http/http_client.h"

#include <curl/curl.h>
#include <openssl/evp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "plantshadow/core/ascii.h"
#include "plantshadow/camera/camera_uri.h"
#include "plantshadow/camera/http/http_digest.h"
#include "plantshadow/core/log.h"

namespace plantshadow {
namespace {

std::size_t WriteBody(char* data, std::size_t size, std::size_t count, void* user) {
  static_cast<std::string*>(user)->append(data, size * count);
  return size * count;
}

std::size_t WriteHeader(char* data, std::size_t size, std::size_t count, void* user) {
  std::string line(data, size * count);
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n')) line.pop_back();
  auto* headers = static_cast<std::vector<std::string>*>(user);
  // A new status line (after a 401 challenge) starts a new header block.
  if (line.rfind("HTTP/", 0) == 0) headers->clear();
  if (!line.empty()) headers->push_back(line);
  return size * count;
}

long Millis(double seconds) { return static_cast<long>(std::lround(seconds * 1000.0)); }

// The values of every header line named `name` (case-insensitive).
std::vector<std::string> HeaderValues(const std::vector<std::string>& lines, const std::string& name) {
  std::vector<std::string> out;
  const std::string want = AsciiLower(name) + ":";
  for (const std::string& line : lines) {
    if (line.size() < want.size() || AsciiLower(line.substr(0, want.size())) != want) continue;
    std::string value = line.substr(want.size());
    const std::size_t first = value.find_first_not_of(" \t");
    out.push_back(first == std::string::npos ? "" : value.substr(first));
  }
  return out;
}

std::string Base64(const std::string& bytes) {
  std::string out(4 * ((bytes.size() + 2) / 3) + 1, '\0');
  const int n = EVP_EncodeBlock(reinterpret_cast<unsigned char*>(out.data()),
                                reinterpret_cast<const unsigned char*>(bytes.data()), static_cast<int>(bytes.size()));
  out.resize(static_cast<std::size_t>(n));
  return out;
}

// Why a 401 is final, when the camera offered nothing this client answers.
std::string AuthNote(const HttpResponse& response) {
  const auto values = HeaderValues(response.headers, "WWW-Authenticate");
  if (values.empty()) return "; the camera sent no WWW-Authenticate challenge";
  const AuthenticateHeaders parsed = ParseWwwAuthenticate(values);
  if (!parsed.digest.empty()) return "";
  // Remote text: at most a few names, each cut short.
  std::string schemes;
  for (std::size_t k = 0; k < parsed.schemes.size() && k < 4; ++k) {
    schemes += (schemes.empty() ? "" : ", ") + Redact(parsed.schemes[k].substr(0, 20));
  }
  if (!parsed.unsupported_algorithms.empty()) {
    schemes += " (Digest algorithm " + Redact(parsed.unsupported_algorithms[0].substr(0, 20)) + ")";
  }
  return "; the camera offers " + (schemes.empty() ? std::string("no scheme") : schemes) +
         ", not HTTP Digest with MD5 or SHA-256 (Basic only over https with allow_basic)";
}

}  // namespace

void EnsureCurlInitialised() {
  static std::once_flag once;
  std::call_once(once, [] { curl_global_init(CURL_GLOBAL_DEFAULT); });
}

std::string DescribeReply(long status, const std::string& body) {
  std::string cut = body.substr(0, 200);
  for (char& c : cut) {
    if (c == '\r' || c == '\n') c = ' ';
    else if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  }
  return "HTTP " + std::to_string(status) + " '" + Redact(cut) + (body.size() > 200 ? "...'" : "'");
}

Status HttpOptions::Check() const {
  if (!(timeout_s > 0) || !(connect_timeout_s > 0) || max_attempts < 1 || !(backoff_initial_s >= 0) ||
      !(backoff_factor >= 1)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "HttpOptions: timeout_s and connect_timeout_s must be > 0, max_attempts >= 1, "
                     "backoff_initial_s >= 0, backoff_factor >= 1");
  }
  return Status::Ok();
}

HttpClient::HttpClient(std::string camera_name, std::string base_url, std::string user, std::string password,
                       HttpOptions options)
    : camera_name_(std::move(camera_name)),
      base_url_(std::move(base_url)),
      user_(std::move(user)),
      password_(std::move(password)),
      options_(options) {
  PS_CHECK(options_.Check().ok(), "invalid HttpOptions");
  EnsureCurlInitialised();
  curl_ = curl_easy_init();
  PS_CHECK(curl_ != nullptr, "curl_easy_init failed");
}

HttpClient::~HttpClient() { curl_easy_cleanup(static_cast<CURL*>(curl_)); }

Result<HttpResponse> HttpClient::Get(const std::string& step, const std::string& path) {
  return Perform(step, base_url_ + path, nullptr, "");
}

Result<HttpResponse> HttpClient::GetUrl(const std::string& step, const std::string& url) {
  return Perform(step, url, nullptr, "");
}

Result<HttpResponse> HttpClient::Post(const std::string& step, const std::string& path, const std::string& body,
                                      const std::string& content_type) {
  return Perform(step, base_url_ + path, &body, content_type);
}

Result<HttpResponse> HttpClient::PostSoap(const std::string& step, const std::string& url, const std::string& body,
                                          const std::string& content_type, HttpAuth auth) {
  return Perform(step, url, &body, content_type, HttpRequestKind{true, auth == HttpAuth::kDigest});
}

bool IsSoapEnvelope(const std::string& body) {
  // The root element's local name; prefixes vary ("s:", "env:", "SOAP-ENV:").
  const std::size_t head = std::min<std::size_t>(body.size(), 512);
  const std::size_t at = body.substr(0, head).find("Envelope");
  return at != std::string::npos && at > 0 && (body[at - 1] == ':' || body[at - 1] == '<');
}

void* HttpClient::Configure(const std::string& url, const std::string* body, const std::string& content_type,
                            const std::string& authorization, HttpResponse& response) {
  CURL* curl = static_cast<CURL*>(curl_);
  // One handle for every request (connection reuse); the options below are set
  // anew each time, GET clears the POST ones.
  curl_easy_setopt(curl, CURLOPT_URL, url.c_str());
  curl_easy_setopt(curl, CURLOPT_NOSIGNAL, 1L);
  curl_easy_setopt(curl, CURLOPT_TIMEOUT_MS, Millis(options_.timeout_s));
  curl_easy_setopt(curl, CURLOPT_CONNECTTIMEOUT_MS, Millis(options_.connect_timeout_s));
  curl_easy_setopt(curl, CURLOPT_WRITEFUNCTION, &WriteBody);
  curl_easy_setopt(curl, CURLOPT_WRITEDATA, &response.body);
  curl_easy_setopt(curl, CURLOPT_HEADERFUNCTION, &WriteHeader);
  curl_easy_setopt(curl, CURLOPT_HEADERDATA, &response.headers);
  curl_easy_setopt(curl, CURLOPT_TCP_NODELAY, 1L);
  // Authentication is ours (http_digest.h), never libcurl's: its Digest would
  // probe with a body-less request first.
  curl_easy_setopt(curl, CURLOPT_USERNAME, nullptr);
  curl_easy_setopt(curl, CURLOPT_PASSWORD, nullptr);
  curl_easy_setopt(curl, CURLOPT_HTTPAUTH, static_cast<long>(CURLAUTH_NONE));
  curl_slist* header_list = nullptr;
  if (!authorization.empty()) {
    header_list = curl_slist_append(header_list, ("Authorization: " + authorization).c_str());
  }
  if (body == nullptr) {
    curl_easy_setopt(curl, CURLOPT_HTTPGET, 1L);
  } else {
    curl_easy_setopt(curl, CURLOPT_POST, 1L);
    curl_easy_setopt(curl, CURLOPT_POSTFIELDS, body->data());
    curl_easy_setopt(curl, CURLOPT_POSTFIELDSIZE_LARGE, static_cast<curl_off_t>(body->size()));
    header_list = curl_slist_append(header_list, ("Content-Type: " + content_type).c_str());
    header_list = curl_slist_append(header_list, "Expect:");
  }
  curl_easy_setopt(curl, CURLOPT_HTTPHEADER, header_list);
  return header_list;
}

// One exchange on the handle (mutex_ held).
long HttpClient::SendOnce(const std::string& url, const std::string* body, const std::string& content_type,
                          const std::string& authorization, HttpResponse& response) {
  CURL* curl = static_cast<CURL*>(curl_);
  response = HttpResponse();
  auto* header_list = static_cast<curl_slist*>(Configure(url, body, content_type, authorization, response));
  ++requests_sent_;
  const CURLcode rc = curl_easy_perform(curl);
  curl_slist_free_all(header_list);
  // Clear the pointers into this call's strings before they go.
  curl_easy_setopt(curl, CURLOPT_HTTPHEADER, nullptr);
  if (rc != CURLE_OK) return rc;
  curl_easy_getinfo(curl, CURLINFO_RESPONSE_CODE, &response.status);
  char* ct = nullptr;
  curl_easy_getinfo(curl, CURLINFO_CONTENT_TYPE, &ct);
  if (ct != nullptr) response.content_type = ct;
  return CURLE_OK;
}

// The Authorization header for the next request to `url`, "" for none.
std::string HttpClient::Authorization(const std::string& url, const std::string* body) {
  if (basic_) return "Basic " + Base64(user_ + ":" + password_);
  if (!digest_.has_challenge() || digest_origin_ != UrlOrigin(url)) return "";
  return digest_.Authorize(user_, password_, body == nullptr ? "GET" : "POST", RequestTarget(url),
                           body == nullptr ? std::string_view() : std::string_view(*body));
}

// Sends the request with its body, and again for each new challenge it draws: a
// 401 to a request without an Authorization or with a kept nonce (the camera may
// have restarted), or a 401 with stale=true. A 401 to the answer of this request's
// own challenge is final (wrong credentials). At most three sends.
long HttpClient::SendAuthenticated(const std::string& url, const std::string* body, const std::string& content_type,
                                   bool credentials, HttpResponse& response) {
  const bool use = credentials && !user_.empty();
  bool answered_fresh = false;
  for (int round = 0; round < 3; ++round) {
    const std::string authorization = use ? Authorization(url, body) : "";
    const long rc = SendOnce(url, body, content_type, authorization, response);
    if (rc != CURLE_OK || response.status != 401) return rc;
    const AuthenticateHeaders offered = ParseWwwAuthenticate(HeaderValues(response.headers, "WWW-Authenticate"));
    const auto challenge = ChooseDigestChallenge(offered);
    if (!challenge) {
      const bool basic_offered =
          std::find(offered.schemes.begin(), offered.schemes.end(), "basic") != offered.schemes.end();
      // Basic only over https, and only when allowed.
      if (!use || basic_ || !basic_offered || !options_.allow_basic || url.rfind("https://", 0) != 0) return rc;
      basic_ = true;
      continue;
    }
    if (!use) {
      // Kept for the next request with credentials (it then needs no 401 of its own).
      if (!digest_.has_challenge()) {
        digest_.Reset(*challenge);
        digest_origin_ = UrlOrigin(url);
      }
      return rc;
    }
    const bool again = authorization.empty() || !answered_fresh || challenge->stale;
    ++digest_challenges_;
    digest_.Reset(*challenge);
    digest_origin_ = UrlOrigin(url);
    if (!again) return rc;
    answered_fresh = true;
  }
  return CURLE_OK;
}

Result<HttpResponse> HttpClient::Perform(const std::string& step, const std::string& url, const std::string* body,
                                         const std::string& content_type, HttpRequestKind kind) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string where = "camera " + camera_name_ + ": " + step;
  std::string last_reply = "no reply";
  bool last_was_timeout = true;
  double backoff = options_.backoff_initial_s;
  for (int attempt = 1; attempt <= options_.max_attempts; ++attempt) {
    if (attempt > 1) {
      std::this_thread::sleep_for(std::chrono::duration<double>(backoff));
      backoff *= options_.backoff_factor;
    }
    HttpResponse response;
    const long rc = SendAuthenticated(url, body, content_type, kind.credentials, response);
    if (rc != CURLE_OK) {
      last_was_timeout = true;
      last_reply = std::string("no reply (") + curl_easy_strerror(static_cast<CURLcode>(rc)) + ")";
      LogDebug(where + ": attempt " + std::to_string(attempt) + " failed: " + last_reply);
      continue;
    }
    // A SOAP envelope is the camera's answer (a fault it means), not a failure to retry.
    if (kind.soap && response.status != 401 && IsSoapEnvelope(response.body)) return response;
    if (response.status >= 500) {
      last_was_timeout = false;
      last_reply = DescribeReply(response.status, response.body);
      LogDebug(where + ": attempt " + std::to_string(attempt) + " failed: " + last_reply);
      continue;
    }
    // Asked without credentials: the 401 tells the driver that HTTP Digest is wanted.
    if (response.status == 401 && kind.soap && !kind.credentials) return response;
    if (response.status == 401) {
      return MakeError(ErrorCode::kAuth, where + ": authentication failed for user '" + user_ + "' (HTTP 401" +
                                             AuthNote(response) + "; check the password in " + kCameraPasswordEnv +
                                             " or the credentials file); reply: " +
                                             DescribeReply(response.status, response.body));
    }
    if (response.status >= 400 && !kind.soap) {
      return MakeError(ErrorCode::kCamera, where + ": the camera refused the request; reply: " +
                                               DescribeReply(response.status, response.body));
    }
    return response;
  }
  return MakeError(last_was_timeout ? ErrorCode::kTimeout : ErrorCode::kCamera,
                   where + ": failed after " + std::to_string(options_.max_attempts) +
                       " attempts; last reply: " + last_reply);
}

}  // namespace plantshadow
