// MqttPublisher: the digital shadow pushed to MQTT subscribers (issue 8, item 5)
// with libmosquitto (MQTT 3.1.1), so AMR fleet managers and other plant systems
// subscribe instead of polling.
//
//   TOPIC/layout   the current layout.json, retained (a new subscriber gets it at
//                  once), QoS 1
//   TOPIC/changes  one event per change (a facility moved/rotated/appeared/
//                  disappeared, a landmark possibly bumped), QoS 1, not retained:
//                  {"capture": ID, "before_capture": ID, "facility": ..., "change": ..., ...}
// Publish calls return once the broker acknowledged the message (PUBACK) or
// with a kTimeout error after `timeout_s`.
// URI: mqtt://HOST[:PORT]/TOPIC (port default 1883; TOPIC without wildcards).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "plantshadow/core/error.h"
#include "plantshadow/history/change_detection.h"

namespace plantshadow {

struct MqttUri {
  std::string host;
  int port = 1883;
  std::string topic;
};

Result<MqttUri> ParseMqttUri(const std::string& text);

// The change events of one report (JSON texts), as published on TOPIC/changes.
std::vector<std::string> ChangeEvents(const ChangeReport& report);

class MqttPublisher {
 public:
  static Result<std::unique_ptr<MqttPublisher>> Connect(const MqttUri& uri, const std::string& client_id,
                                                        double timeout_s = 5.0);
  ~MqttPublisher();
  MqttPublisher(const MqttPublisher&) = delete;
  MqttPublisher& operator=(const MqttPublisher&) = delete;

  Status PublishLayout(const std::string& layout_json);
  Status PublishChanges(const ChangeReport& report);
  const MqttUri& uri() const { return uri_; }

 private:
  struct Impl;
  explicit MqttPublisher(std::unique_ptr<Impl> impl, MqttUri uri);
  Status Publish(const std::string& topic, const std::string& payload, bool retain);
  std::unique_ptr<Impl> impl_;
  MqttUri uri_;
};

}  // namespace plantshadow
