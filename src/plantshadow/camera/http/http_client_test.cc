#include "plantshadow/camera/http/http_client.h"

#include <httplib.h>

#include <atomic>
#include <map>
#include <mutex>
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "plantshadow/camera/camera_uri.h"
#include "plantshadow/camera/http/http_digest.h"

namespace plantshadow {
namespace {

// A loopback server whose answers the test chooses; counts the requests it got.
class TestServer {
 public:
  TestServer() {
    server_.Get("/ok", [](const httplib::Request&, httplib::Response& res) { res.set_content("fine", "text/plain"); });
    server_.Get("/busy", [this](const httplib::Request&, httplib::Response& res) {
      res.status = ++busy_calls_ < 3 ? 503 : 200;
      res.set_content(res.status == 200 ? "after retries" : "Error: busy\n", "text/plain");
    });
    server_.Get("/broken", [](const httplib::Request&, httplib::Response& res) {
      res.status = 500;
      res.set_content("Error: always\n", "text/plain");
    });
    server_.Get("/auth", [](const httplib::Request&, httplib::Response& res) {
      res.status = 401;
      res.set_content("Unauthorized", "text/plain");
    });
    server_.Get("/missing", [](const httplib::Request&, httplib::Response& res) {
      res.status = 404;
      res.set_content("no such thing", "text/plain");
    });
    server_.Post("/soap", [](const httplib::Request& req, httplib::Response& res) {
      res.status = 400;
      res.set_content("fault for " + req.body, "application/soap+xml");
    });
    server_.Post("/fault500", [this](const httplib::Request& req, httplib::Response& res) {
      ++fault_calls_;
      if (req.has_header("Authorization")) ++with_authorization_;
      res.status = 500;
      res.set_content("<?xml version=\"1.0\"?><env:Envelope xmlns:env=\"http://www.w3.org/2003/05/soap-envelope\">"
                      "<env:Body><env:Fault/></env:Body></env:Envelope>",
                      "application/soap+xml");
    });
    server_.Post("/plain500", [this](const httplib::Request&, httplib::Response& res) {
      ++fault_calls_;
      res.status = 500;
      res.set_content("<html>Internal Server Error</html>", "text/html");
    });
    port_ = server_.bind_to_any_port("127.0.0.1");
    thread_ = std::thread([this] { server_.listen_after_bind(); });
    while (!server_.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ~TestServer() {
    server_.stop();
    thread_.join();
  }
  std::string base() const { return "http://127.0.0.1:" + std::to_string(port_); }
  int busy_calls() const { return busy_calls_; }
  int fault_calls() const { return fault_calls_; }
  int with_authorization() const { return with_authorization_; }

 private:
  httplib::Server server_;
  int port_ = 0;
  std::atomic<int> busy_calls_{0};
  std::atomic<int> fault_calls_{0};
  std::atomic<int> with_authorization_{0};
  std::thread thread_;
};

HttpOptions Fast() {
  HttpOptions o;
  o.timeout_s = 2;
  o.backoff_initial_s = 0.001;
  return o;
}

TEST(HttpClient, RetriesServerErrorsThenReportsTheLastReply) {
  TestServer server;
  HttpClient http("test://cam", server.base(), "", "", Fast());
  auto ok = http.Get("step ok", "/ok");
  ASSERT_TRUE(ok.ok()) << ok.error().ToString();
  EXPECT_EQ(ok->status, 200);
  EXPECT_EQ(ok->body, "fine");
  auto busy = http.Get("step busy", "/busy");
  ASSERT_TRUE(busy.ok()) << busy.error().ToString();
  EXPECT_EQ(busy->body, "after retries");
  EXPECT_EQ(server.busy_calls(), 3);
  const int before = http.requests_sent();
  auto broken = http.Get("step broken", "/broken");
  ASSERT_FALSE(broken.ok());
  EXPECT_EQ(http.requests_sent() - before, 3);
  EXPECT_EQ(broken.error().code, ErrorCode::kCamera);
  EXPECT_NE(broken.error().message.find("camera test://cam: step broken: failed after 3 attempts"),
            std::string::npos)
      << broken.error().message;
  EXPECT_NE(broken.error().message.find("HTTP 500 'Error: always '"), std::string::npos) << broken.error().message;
}

TEST(HttpClient, AuthFailureIsImmediateAndNeverShowsThePassword) {
  TestServer server;
  HttpClient http("test://cam", server.base(), "admin", "secret-pw-3", Fast());
  auto refused = http.Get("step auth", "/auth");
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().code, ErrorCode::kAuth);
  EXPECT_EQ(http.requests_sent(), 1);
  EXPECT_NE(refused.error().message.find(kCameraPasswordEnv), std::string::npos);
  EXPECT_NE(refused.error().message.find("'admin'"), std::string::npos);
  EXPECT_EQ(refused.error().message.find("secret-pw-3"), std::string::npos);
}

TEST(HttpClient, ClientErrorsAreCameraErrorsExceptForSoap) {
  TestServer server;
  HttpClient http("test://cam", server.base(), "", "", Fast());
  auto missing = http.Get("step missing", "/missing");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kCamera);
  EXPECT_NE(missing.error().message.find("HTTP 404 'no such thing'"), std::string::npos);
  auto soap = http.PostSoap("step soap", server.base() + "/soap", "<x/>", "application/soap+xml");
  ASSERT_TRUE(soap.ok()) << soap.error().ToString();
  EXPECT_EQ(soap->status, 400);
  EXPECT_EQ(soap->body, "fault for <x/>");
}

// A SOAP fault is the camera's answer in any HTTP status: returned after one
// request; a 500 that is not SOAP (a proxy, a crashed web server) is retried.
TEST(HttpClient, SoapFaultsInHttp500AreAnswersNotRetriedButOther500sAre) {
  TestServer server;
  HttpClient http("test://cam", server.base(), "admin", "pw", Fast());
  auto fault = http.PostSoap("step fault", server.base() + "/fault500", "<x/>", "application/soap+xml",
                             HttpClient::HttpAuth::kNone);
  ASSERT_TRUE(fault.ok()) << fault.error().ToString();
  EXPECT_EQ(fault->status, 500);
  EXPECT_EQ(server.fault_calls(), 1);
  EXPECT_EQ(server.with_authorization(), 0) << "kNone sends no HTTP credentials";
  auto plain = http.PostSoap("step plain", server.base() + "/plain500", "<x/>", "application/soap+xml");
  ASSERT_FALSE(plain.ok());
  EXPECT_EQ(server.fault_calls(), 1 + 3);
  EXPECT_TRUE(IsSoapEnvelope("<s:Envelope xmlns:s=\"x\"/>"));
  EXPECT_TRUE(IsSoapEnvelope("<?xml version=\"1.0\"?>\n<Envelope/>"));
  EXPECT_FALSE(IsSoapEnvelope("<html>Envelope</html>"));
}

TEST(HttpClient, NobodyListeningIsATimeoutError) {
  // Port 1 (tcpmux): nothing listens on loopback, the connection is refused at once.
  HttpClient http("test://cam", "http://127.0.0.1:1", "", "", Fast());
  auto none = http.Get("step none", "/ok");
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().code, ErrorCode::kTimeout);
  EXPECT_EQ(http.requests_sent(), 3);
}

// A camera that takes only HTTP Digest (SHA-256, qop=auth) and answers a POST
// without a body with 400, as real ones do. Its nonce goes stale after
// `stale_after` answers; nc must grow with every request on a nonce.
class DigestOnlyServer {
 public:
  explicit DigestOnlyServer(std::string password, int stale_after = 1000) : password_(std::move(password)),
                                                                           stale_after_(stale_after) {
    auto handler = [this](const httplib::Request& req, httplib::Response& res) { Answer(req, res); };
    server_.Post("/onvif/device_service", handler);
    server_.Get("/snapshot", handler);
    port_ = server_.bind_to_any_port("127.0.0.1");
    thread_ = std::thread([this] { server_.listen_after_bind(); });
    while (!server_.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ~DigestOnlyServer() {
    server_.stop();
    thread_.join();
  }
  std::string base() const { return "http://127.0.0.1:" + std::to_string(port_); }
  int requests() const { return requests_; }
  int empty_posts() const { return empty_posts_; }
  int challenges() const { return challenges_; }
  int accepted() const { return accepted_; }
  void Restart() {  // a rebooted camera: its nonces are unknown now
    std::lock_guard<std::mutex> lock(mutex_);
    ++generation_;
    uses_ = 0;
    last_nc_ = 0;
  }

 private:
  std::string Nonce() const { return "n" + std::to_string(generation_) + "-" + std::to_string(nonce_index_); }
  void Challenge(httplib::Response& res, bool stale) {
    ++challenges_;
    res.status = 401;
    res.set_header("WWW-Authenticate", "Digest realm=\"cam\", qop=\"auth\", algorithm=SHA-256, nonce=\"" + Nonce() +
                                           "\", opaque=\"op\"" + (stale ? ", stale=true" : ""));
    res.set_content("Unauthorized", "text/plain");
  }
  void Answer(const httplib::Request& req, httplib::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++requests_;
    if (req.method == "POST" && req.body.empty()) {
      ++empty_posts_;
      res.status = 400;
      res.set_content("No SOAP message in the request body", "text/plain");
      return;
    }
    const std::string header = req.get_header_value("Authorization");
    const auto parsed = ParseWwwAuthenticate({header});  // the same auth-param grammar
    if (header.empty() || parsed.schemes.empty()) return Challenge(res, false);
    std::map<std::string, std::string> p;
    for (const char* key : {"username", "realm", "uri", "nonce", "nc", "cnonce", "qop", "response", "opaque"}) {
      const std::string k = std::string(key) + "=";
      const auto at = header.find(k);
      if (at == std::string::npos) continue;
      std::size_t i = at + k.size();
      const bool quoted = header[i] == '"';
      const std::size_t end = quoted ? header.find('"', i + 1) : header.find(',', i);
      p[key] = header.substr(i + (quoted ? 1 : 0), (end == std::string::npos ? header.size() : end) - i - (quoted ? 1 : 0));
    }
    if (p["nonce"] != Nonce() || p["nc"].empty()) return Challenge(res, false);  // not ours (a restart)
    DigestChallenge c;
    c.realm = "cam";
    c.nonce = p["nonce"];
    c.algorithm = DigestAlgorithm::kSha256;
    c.qop_auth = true;
    const std::uint32_t nc = static_cast<std::uint32_t>(std::stoul(p["nc"], nullptr, 16));
    const std::string expected = DigestResponse(c, "admin", password_, {req.method, req.target, req.body, nc, p["cnonce"]});
    if (p["uri"] != req.target || p["response"] != expected || p["opaque"] != "op" || p["qop"] != "auth" ||
        nc <= last_nc_) {
      return Challenge(res, false);
    }
    last_nc_ = nc;
    if (++uses_ > stale_after_) {  // right credentials on an old nonce
      ++nonce_index_;
      uses_ = 0;
      last_nc_ = 0;
      return Challenge(res, true);
    }
    ++accepted_;
    res.set_content("ok " + req.body, "text/plain");
  }

  httplib::Server server_;
  std::string password_;
  int stale_after_;
  int port_ = 0;
  std::thread thread_;
  std::mutex mutex_;
  int generation_ = 0, nonce_index_ = 0, uses_ = 0;
  std::uint32_t last_nc_ = 0;
  std::atomic<int> requests_{0}, empty_posts_{0}, challenges_{0}, accepted_{0};
};

// The first request goes with its body and its 401 is answered on a real request;
// the nonce is kept (one request each after that, nc counting up), a stale nonce
// costs one more round, a restarted camera too; never a body-less probe.
TEST(HttpClientDigest, AnswersTheChallengeWithTheBodyAndKeepsTheNonce) {
  DigestOnlyServer server("pw-digest-1", /*stale_after=*/4);
  HttpClient http("test://cam", server.base(), "admin", "pw-digest-1", Fast());
  const std::string url = server.base() + "/onvif/device_service";
  auto first = http.PostSoap("GetProfiles", url, "<x>1</x>", "application/soap+xml");
  ASSERT_TRUE(first.ok()) << first.error().ToString();
  EXPECT_EQ(first->status, 200);
  EXPECT_EQ(first->body, "ok <x>1</x>");
  EXPECT_EQ(server.requests(), 2);  // the request with its body (401), then answered
  for (int k = 2; k <= 4; ++k) {
    auto next = http.Post("step", "/onvif/device_service", "<x>" + std::to_string(k) + "</x>", "text/xml");
    ASSERT_TRUE(next.ok()) << next.error().ToString();
    EXPECT_EQ(next->body, "ok <x>" + std::to_string(k) + "</x>");
  }
  EXPECT_EQ(server.requests(), 5) << "the kept nonce: one request each";
  auto stale = http.Get("snapshot", "/snapshot");  // the 5th use of the nonce: stale=true
  ASSERT_TRUE(stale.ok()) << stale.error().ToString();
  EXPECT_EQ(server.requests(), 7);
  server.Restart();
  auto restarted = http.Post("step", "/onvif/device_service", "<x>r</x>", "text/xml");
  ASSERT_TRUE(restarted.ok()) << restarted.error().ToString();
  EXPECT_EQ(server.requests(), 9);
  EXPECT_EQ(server.empty_posts(), 0);
  EXPECT_EQ(server.accepted(), 6);
  EXPECT_EQ(http.digest_challenges(), 3);
}

TEST(HttpClientDigest, AWrongPasswordIsOneAuthErrorAfterTwoRequests) {
  DigestOnlyServer server("right-pw");
  HttpClient http("test://cam", server.base(), "admin", "wrong-pw-77", Fast());
  auto refused = http.Post("GetProfiles", "/onvif/device_service", "<x/>", "text/xml");
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().code, ErrorCode::kAuth);
  EXPECT_EQ(server.requests(), 2);
  EXPECT_EQ(server.empty_posts(), 0);
  EXPECT_EQ(refused.error().message.find("wrong-pw-77"), std::string::npos);
  EXPECT_NE(refused.error().message.find("authentication failed for user 'admin'"), std::string::npos)
      << refused.error().message;
}

// A challenge drawn without credentials (an ONVIF PRE_AUTH call, or WS-Security
// refused) is kept: the next request with credentials needs no 401 of its own.
TEST(HttpClientDigest, AChallengeToARequestWithoutCredentialsIsKept) {
  DigestOnlyServer server("pw-3");
  HttpClient http("test://cam", server.base(), "admin", "pw-3", Fast());
  const std::string url = server.base() + "/onvif/device_service";
  auto none = http.PostSoap("GetServices", url, "<x/>", "application/soap+xml", HttpClient::HttpAuth::kNone);
  ASSERT_TRUE(none.ok()) << none.error().ToString();
  EXPECT_EQ(none->status, 401);
  auto digest = http.PostSoap("GetProfiles", url, "<y/>", "application/soap+xml");
  ASSERT_TRUE(digest.ok()) << digest.error().ToString();
  EXPECT_EQ(digest->body, "ok <y/>");
  EXPECT_EQ(server.requests(), 2);
}

TEST(HttpClientDigest, ACameraOfferingNoDigestIsNamedInTheError) {
  httplib::Server basic_only;
  basic_only.Get("/x", [](const httplib::Request&, httplib::Response& res) {
    res.status = 401;
    res.set_header("WWW-Authenticate", "Basic realm=\"cam\"");
  });
  const int port = basic_only.bind_to_any_port("127.0.0.1");
  std::thread t([&] { basic_only.listen_after_bind(); });
  while (!basic_only.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  HttpClient http("test://cam", "http://127.0.0.1:" + std::to_string(port), "admin", "pw", Fast());
  auto refused = http.Get("step", "/x");
  basic_only.stop();
  t.join();
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().code, ErrorCode::kAuth);
  EXPECT_NE(refused.error().message.find("the camera offers basic, not HTTP Digest"), std::string::npos)
      << refused.error().message;
  EXPECT_EQ(http.requests_sent(), 1) << "Basic is never sent over plain http";
}

TEST(DescribeReply, CutsAndCleansTheBody) {
  EXPECT_EQ(DescribeReply(500, "a\r\nb"), "HTTP 500 'a  b'");
  EXPECT_EQ(DescribeReply(200, std::string(300, 'x')), "HTTP 200 '" + std::string(200, 'x') + "...'");
}

}  // namespace
}  // namespace plantshadow
