#include "plantshadow/server/mqtt_publisher.h"

#include <mosquitto.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <set>

#include <nlohmann/json.hpp>

#include "plantshadow/core/units.h"

namespace plantshadow {

Result<MqttUri> ParseMqttUri(const std::string& text) {
  const auto bad = [&](const std::string& why) {
    return MakeError(ErrorCode::kInvalidArgument, "--mqtt \"" + text + "\": " + why + " (expected mqtt://HOST[:PORT]/TOPIC)");
  };
  const std::string scheme = "mqtt://";
  if (text.rfind(scheme, 0) != 0) return bad("must start with mqtt://");
  const std::string rest = text.substr(scheme.size());
  const auto slash = rest.find('/');
  if (slash == std::string::npos || slash + 1 >= rest.size()) return bad("no topic");
  MqttUri uri;
  std::string authority = rest.substr(0, slash);
  uri.topic = rest.substr(slash + 1);
  if (uri.topic.find_first_of("+#") != std::string::npos) return bad("the topic must not hold wildcards");
  if (uri.topic.back() == '/') uri.topic.pop_back();
  if (authority.find('@') != std::string::npos) return bad("credentials in the URI are not supported");
  const auto colon = authority.rfind(':');
  if (colon != std::string::npos) {
    try {
      size_t used = 0;
      uri.port = std::stoi(authority.substr(colon + 1), &used);
      if (used != authority.size() - colon - 1) return bad("the port is not a number");
    } catch (const std::exception&) {
      return bad("the port is not a number");
    }
    if (uri.port < 1 || uri.port > 65535) return bad("the port must be in 1..65535");
    authority = authority.substr(0, colon);
  }
  if (authority.empty()) return bad("no host");
  uri.host = authority;
  return uri;
}

std::vector<std::string> ChangeEvents(const ChangeReport& report) {
  std::vector<std::string> events;
  for (const FacilityChange& c : report.facilities) {
    if (!c.Changed()) continue;
    nlohmann::json j = {{"capture", report.after_capture},
                        {"before_capture", report.before_capture},
                        {"captured_at", report.after_time},
                        {"facility", c.id},
                        {"name", c.name},
                        {"change", ToString(c.kind)}};
    if (c.has_after) j["pose"] = {{"x", c.after.position.x()}, {"y", c.after.position.y()}, {"yaw_deg", RadToDeg(c.after.yaw)}};
    if (c.has_before) j["before"] = {{"x", c.before.position.x()}, {"y", c.before.position.y()}, {"yaw_deg", RadToDeg(c.before.yaw)}};
    if (c.has_before && c.has_after) {
      j["translation_mm"] = 1e3 * c.translation;
      j["rotation_deg"] = RadToDeg(c.rotation);
    }
    events.push_back(j.dump());
  }
  for (const LandmarkChange& l : report.possibly_bumped_landmarks) {
    events.push_back(nlohmann::json{{"capture", report.after_capture},
                                    {"before_capture", report.before_capture},
                                    {"landmark", l.id},
                                    {"tag_id", l.tag_id},
                                    {"change", "possibly bumped"},
                                    {"reason", l.reason}}
                         .dump());
  }
  return events;
}

struct MqttPublisher::Impl {
  mosquitto* mosq = nullptr;
  std::mutex mutex;
  std::condition_variable cv;
  std::set<int> acked;
  bool connected = false;
  int connect_rc = -1;
  double timeout_s = 5.0;
  bool loop_started = false;
  ~Impl() {
    if (mosq) {
      if (connected) mosquitto_disconnect(mosq);
      if (loop_started) mosquitto_loop_stop(mosq, true);
      mosquitto_destroy(mosq);
    }
  }
};

namespace {
std::once_flag mosquitto_init;
}

MqttPublisher::MqttPublisher(std::unique_ptr<Impl> impl, MqttUri uri) : impl_(std::move(impl)), uri_(std::move(uri)) {}
MqttPublisher::~MqttPublisher() = default;

Result<std::unique_ptr<MqttPublisher>> MqttPublisher::Connect(const MqttUri& uri, const std::string& client_id,
                                                              double timeout_s) {
  std::call_once(mosquitto_init, [] { mosquitto_lib_init(); });
  auto impl = std::make_unique<Impl>();
  impl->timeout_s = timeout_s;
  impl->mosq = mosquitto_new(client_id.c_str(), true, impl.get());
  if (!impl->mosq) return MakeError(ErrorCode::kInternal, "mqtt: mosquitto_new failed");
  mosquitto_int_option(impl->mosq, MOSQ_OPT_PROTOCOL_VERSION, MQTT_PROTOCOL_V311);
  mosquitto_connect_callback_set(impl->mosq, [](mosquitto*, void* obj, int rc) {
    auto* self = static_cast<Impl*>(obj);
    std::lock_guard<std::mutex> lock(self->mutex);
    self->connect_rc = rc;
    self->connected = rc == 0;
    self->cv.notify_all();
  });
  mosquitto_publish_callback_set(impl->mosq, [](mosquitto*, void* obj, int mid) {
    auto* self = static_cast<Impl*>(obj);
    std::lock_guard<std::mutex> lock(self->mutex);
    self->acked.insert(mid);
    self->cv.notify_all();
  });
  const std::string where = "mqtt://" + uri.host + ":" + std::to_string(uri.port);
  int rc = mosquitto_connect(impl->mosq, uri.host.c_str(), uri.port, 30);
  if (rc != MOSQ_ERR_SUCCESS)
    return MakeError(ErrorCode::kIo, "mqtt: cannot connect to " + where + ": " + mosquitto_strerror(rc));
  rc = mosquitto_loop_start(impl->mosq);
  if (rc != MOSQ_ERR_SUCCESS) return MakeError(ErrorCode::kInternal, std::string("mqtt: ") + mosquitto_strerror(rc));
  impl->loop_started = true;
  {
    std::unique_lock<std::mutex> lock(impl->mutex);
    if (!impl->cv.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return impl->connect_rc >= 0; }))
      return MakeError(ErrorCode::kTimeout, "mqtt: " + where + " did not accept the connection within " +
                                                std::to_string(timeout_s) + " s");
    if (!impl->connected)
      return MakeError(ErrorCode::kAuth, "mqtt: " + where + " refused the connection: " +
                                             mosquitto_connack_string(impl->connect_rc));
  }
  return std::unique_ptr<MqttPublisher>(new MqttPublisher(std::move(impl), uri));
}

Status MqttPublisher::Publish(const std::string& topic, const std::string& payload, bool retain) {
  int mid = 0;
  const int rc = mosquitto_publish(impl_->mosq, &mid, topic.c_str(), static_cast<int>(payload.size()), payload.data(), 1,
                                   retain);
  if (rc != MOSQ_ERR_SUCCESS)
    return MakeError(ErrorCode::kIo, "mqtt: publish to " + topic + " failed: " + mosquitto_strerror(rc));
  std::unique_lock<std::mutex> lock(impl_->mutex);
  if (!impl_->cv.wait_for(lock, std::chrono::duration<double>(impl_->timeout_s), [&] { return impl_->acked.count(mid) > 0; }))
    return MakeError(ErrorCode::kTimeout, "mqtt: the broker did not acknowledge the message on " + topic);
  impl_->acked.erase(mid);
  return Status::Ok();
}

Status MqttPublisher::PublishLayout(const std::string& layout_json) { return Publish(uri_.topic + "/layout", layout_json, true); }

Status MqttPublisher::PublishChanges(const ChangeReport& report) {
  for (const std::string& event : ChangeEvents(report)) PS_RETURN_IF_ERROR(Publish(uri_.topic + "/changes", event, false));
  return Status::Ok();
}

}  // namespace plantshadow
