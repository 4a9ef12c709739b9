// HttpClient: the camera drivers' HTTP (libcurl; VAPIX and ONVIF alike), with Digest authentication,
// timeouts, and retries with exponential backoff.
//
// Contract:
// - Request(step, method, path, body) sends to base_url + path. HTTP Digest
//   (RFC 7616, MD5 or SHA-256, qop=auth; http_digest.h) is computed here, not by
//   libcurl, whose CURLAUTH_DIGEST first sends a body-less probe (Content-Length 0)
//   that real cameras answer with 400 or 500: every request goes with its body; a
//   401 challenge is answered by sending the request again with the Authorization;
//   the nonce is kept for the next requests to the same origin (nc counts up, a
//   fresh cnonce each), and a 401 with stale=true or to a kept nonce draws one new
//   round. A 401 to the answer of its own challenge is a kAuth error. Basic only
//   when `allow_basic` and the URL is https, and only if the camera offers no Digest.
//   Credentials never go into a URL or a log line.
// - GET, Post, GetUrl always offer credentials. PostSoap sends HTTP credentials only
//   with HttpAuth::kDigest: an ONVIF request carries one credential level (Core: a
//   client should not send WS-Security and HTTP Digest together), and a PRE_AUTH
//   call none; a Digest challenge drawn by such a request is kept for the next
//   request with credentials.
// - A timeout, a refused or dropped connection, or an HTTP 5xx is retried up to
//   max_attempts times, waiting backoff_initial_s * backoff_factor^k between tries;
//   then a kTimeout (no answer) or kCamera (5xx) error. HTTP 401 is a kAuth error at
//   once (no retry: wrong credentials do not get better). Other 4xx: kCamera.
// - Every error message names the camera (`camera_name`, e.g. "vapix://admin@host:80"),
//   the step ("ptz.cgi move"), and the last reply (status and first 200 bytes of
//   the body, passed through Redact); never the password.
// - Thread-safe: one connection, requests serialised by a mutex.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "plantshadow/camera/http/http_digest.h"
#include "plantshadow/core/error.h"

namespace plantshadow {

struct HttpOptions {
  double timeout_s = 5.0;
  double connect_timeout_s = 2.0;
  int max_attempts = 3;
  double backoff_initial_s = 0.1;
  double backoff_factor = 2.0;
  bool allow_basic = false;  // honoured only over https
  Status Check() const;
};

struct HttpResponse {
  long status = 0;
  std::string content_type;
  std::string body;
  std::vector<std::string> headers;  // raw "Name: value" lines
};

// How Perform treats a request.
struct HttpRequestKind {
  bool soap = false;  // return SOAP envelopes (any status) and 4xx as responses
  bool credentials = true;
};

class HttpClient {
 public:
  // base_url: "http://host:port" without a trailing slash and without user info.
  HttpClient(std::string camera_name, std::string base_url, std::string user, std::string password,
             HttpOptions options);
  ~HttpClient();
  HttpClient(const HttpClient&) = delete;
  HttpClient& operator=(const HttpClient&) = delete;

  Result<HttpResponse> Get(const std::string& step, const std::string& path);
  Result<HttpResponse> Post(const std::string& step, const std::string& path, const std::string& body,
                            const std::string& content_type);
  // Get of an absolute URL (ONVIF snapshot URIs); same credentials and rules.
  Result<HttpResponse> GetUrl(const std::string& step, const std::string& url);
  // Post to an absolute URL (SOAP). A reply that is a SOAP envelope is the camera's
  // answer whatever its HTTP status (faults travel with 400 or 500): returned, never
  // retried. Other 4xx are returned too; a 5xx without an envelope is retried.
  enum class HttpAuth { kNone, kDigest };
  Result<HttpResponse> PostSoap(const std::string& step, const std::string& url, const std::string& body,
                                const std::string& content_type, HttpAuth auth = HttpAuth::kDigest);

  const std::string& camera_name() const { return camera_name_; }
  const std::string& base_url() const { return base_url_; }
  const std::string& user() const { return user_; }
  const HttpOptions& options() const { return options_; }
  // The password, for the drivers' own authentication headers (WS-Security); never log it.
  const std::string& password() const { return password_; }
  // Requests sent, retries and Digest rounds included (for tests and benchmarks).
  int requests_sent() const { return requests_sent_; }
  // 401 challenges answered (a first one, stale nonces, a restarted camera).
  int digest_challenges() const { return digest_challenges_; }

 private:
  Result<HttpResponse> Perform(const std::string& step, const std::string& url, const std::string* body,
                               const std::string& content_type, HttpRequestKind kind = HttpRequestKind());
  // Sets the handle's options for one request; returns the header list to free.
  void* Configure(const std::string& url, const std::string* body, const std::string& content_type,
                  const std::string& authorization, HttpResponse& response);
  // One exchange; a CURLcode. SendAuthenticated adds the Digest rounds.
  long SendOnce(const std::string& url, const std::string* body, const std::string& content_type,
                const std::string& authorization, HttpResponse& response);
  long SendAuthenticated(const std::string& url, const std::string* body, const std::string& content_type,
                         bool credentials, HttpResponse& response);
  std::string Authorization(const std::string& url, const std::string* body);
  std::string camera_name_;
  std::string base_url_;
  std::string user_;
  std::string password_;
  HttpOptions options_;
  std::mutex mutex_;
  void* curl_ = nullptr;  // CURL*
  int requests_sent_ = 0;
  int digest_challenges_ = 0;
  DigestSession digest_;     // the kept challenge (mutex_)
  std::string digest_origin_;  // the origin it was drawn from
  bool basic_ = false;         // Basic chosen (https, allow_basic, no Digest offered)
};

// Process-wide curl_global_init (idempotent, thread-safe).
void EnsureCurlInitialised();

// True when `body` is a SOAP envelope (a camera's answer, fault or not).
bool IsSoapEnvelope(const std::string& body);

// "reply: HTTP 500 'Error: ...'" with the body cut to 200 bytes and redacted.
std::string DescribeReply(long status, const std::string& body);

}  // namespace plantshadow
