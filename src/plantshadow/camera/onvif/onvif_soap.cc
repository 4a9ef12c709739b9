#include "plantshadow/camera/onvif/onvif_soap.h"

#include <charconv>
#include <cmath>

#include <cstring>

#include "plantshadow/core/log.h"

namespace plantshadow {

std::string XmlEscape(const std::string& text) {
  std::string o;
  for (char c : text) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&apos;"; break;
      default: o.push_back(c);
    }
  }
  return o;
}

std::string SoapEnvelope(const std::string& header_xml, const std::string& body_xml) {
  return std::string("<?xml version=\"1.0\" encoding=\"UTF-8\"?>") +
         "<s:Envelope xmlns:s=\"http://www.w3.org/2003/05/soap-envelope\" "
         "xmlns:tds=\"http://www.onvif.org/ver10/device/wsdl\" "
         "xmlns:trt=\"http://www.onvif.org/ver10/media/wsdl\" "
         "xmlns:tptz=\"http://www.onvif.org/ver20/ptz/wsdl\" "
         "xmlns:tt=\"http://www.onvif.org/ver10/schema\">" +
         (header_xml.empty() ? std::string() : "<s:Header>" + header_xml + "</s:Header>") + "<s:Body>" + body_xml +
         "</s:Body></s:Envelope>";
}

const char* LocalName(const char* qualified) {
  const char* colon = std::strrchr(qualified, ':');
  return colon ? colon + 1 : qualified;
}

pugi::xml_node Child(pugi::xml_node node, const char* local) {
  for (pugi::xml_node c = node.first_child(); c; c = c.next_sibling()) {
    if (c.type() == pugi::node_element && std::strcmp(LocalName(c.name()), local) == 0) return c;
  }
  return {};
}

pugi::xml_node Descendant(pugi::xml_node node, const char* local) {
  return node.find_node([local](pugi::xml_node n) {
    return n.type() == pugi::node_element && std::strcmp(LocalName(n.name()), local) == 0;
  });
}

std::vector<pugi::xml_node> Descendants(pugi::xml_node node, const char* local) {
  std::vector<pugi::xml_node> out;
  struct Walker : pugi::xml_tree_walker {
    const char* local = nullptr;
    std::vector<pugi::xml_node>* out = nullptr;
    bool for_each(pugi::xml_node& n) override {
      if (n.type() == pugi::node_element && std::strcmp(LocalName(n.name()), local) == 0) out->push_back(n);
      return true;
    }
  } walker;
  walker.local = local;
  walker.out = &out;
  node.traverse(walker);
  return out;
}

pugi::xml_node SoapBody(const pugi::xml_document& doc) {
  return Child(Child(doc, "Envelope"), "Body");
}

std::string XmlText(pugi::xml_node node) {
  const std::string t = node.text().as_string();
  const auto first = t.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  return t.substr(first, t.find_last_not_of(" \t\r\n") - first + 1);
}

Result<std::shared_ptr<pugi::xml_document>> ParseSoapReply(const std::string& body, const std::string& what) {
  auto doc = std::make_shared<pugi::xml_document>();
  const pugi::xml_parse_result parsed = doc->load_buffer(body.data(), body.size());
  if (!parsed) {
    return MakeError(ErrorCode::kProtocol, what + ": the reply is not XML (" + parsed.description() + " at byte " +
                                               std::to_string(parsed.offset) + ")");
  }
  const pugi::xml_node soap_body = SoapBody(*doc);
  if (!soap_body) return MakeError(ErrorCode::kProtocol, what + ": the reply is not a SOAP envelope with a Body");
  if (const pugi::xml_node fault = Child(soap_body, "Fault")) {
    // A remote text: cut where it enters (a 50 kB Reason is no message).
    const std::string reason = TruncateText(XmlText(Descendant(Child(fault, "Reason"), "Text")), kMaxRemoteTextBytes);
    std::string codes;  // Code/Value, then each nested Subcode/Value in order
    for (pugi::xml_node v : Descendants(Child(fault, "Code"), "Value")) {
      codes += (codes.empty() ? "" : " / ") + XmlText(v);
    }
    const bool auth = codes.find("NotAuthorized") != std::string::npos;
    return MakeError(auth ? ErrorCode::kAuth : ErrorCode::kCamera,
                     what + ": SOAP fault " + codes + (reason.empty() ? "" : " '" + reason + "'"));
  }
  return doc;
}

namespace {

OnvifRange Range(pugi::xml_node range) {
  return OnvifRange{Child(range, "Min").text().as_double(), Child(range, "Max").text().as_double()};
}

}  // namespace

Result<OnvifPtzOptions> ParsePtzConfigurationOptions(const pugi::xml_document& doc) {
  const pugi::xml_node spaces = Descendant(SoapBody(doc), "Spaces");
  if (!spaces) {
    return MakeError(ErrorCode::kProtocol, "GetConfigurationOptions: the reply has no PTZConfigurationOptions/Spaces");
  }
  OnvifPtzOptions options;
  for (pugi::xml_node c = spaces.first_child(); c; c = c.next_sibling()) {
    const char* name = LocalName(c.name());
    if (std::strcmp(name, "AbsolutePanTiltPositionSpace") == 0) {
      options.pan_tilt_spaces.push_back(
          {XmlText(Child(c, "URI")), Range(Child(c, "XRange")), Range(Child(c, "YRange"))});
    } else if (std::strcmp(name, "AbsoluteZoomPositionSpace") == 0) {
      options.zoom_spaces.push_back({XmlText(Child(c, "URI")), Range(Child(c, "XRange")), {}});
    }
  }
  return options;
}

Result<std::vector<OnvifProfile>> ParseProfiles(const pugi::xml_document& doc) {
  std::vector<OnvifProfile> out;
  for (pugi::xml_node p : Descendants(SoapBody(doc), "Profiles")) {
    OnvifProfile profile;
    profile.token = p.attribute("token").as_string();
    if (const pugi::xml_node ptz = Child(p, "PTZConfiguration")) {
      profile.ptz_configuration_token = ptz.attribute("token").as_string();
      // The schema's own spelling: DefaultAbsolutePantTiltPositionSpace.
      profile.default_pan_tilt_space = XmlText(Child(ptz, "DefaultAbsolutePantTiltPositionSpace"));
    }
    if (profile.token.empty()) return MakeError(ErrorCode::kProtocol, "GetProfiles: a profile has no token attribute");
    out.push_back(profile);
  }
  if (out.empty()) return MakeError(ErrorCode::kProtocol, "GetProfiles: the camera lists no media profile");
  return out;
}

namespace {

OnvifMoveState MoveStateOf(const std::string& pan_tilt, const std::string& zoom) {
  if (pan_tilt == "MOVING" || zoom == "MOVING") return OnvifMoveState::kMoving;
  const bool any = !pan_tilt.empty() || !zoom.empty();
  const bool idle = (pan_tilt.empty() || pan_tilt == "IDLE") && (zoom.empty() || zoom == "IDLE");
  return any && idle ? OnvifMoveState::kIdle : OnvifMoveState::kUnknown;
}

// An xs:float attribute as a finite number (pugixml's as_double reads "abc" as 0).
Result<double> StatusNumber(pugi::xml_attribute attribute, const std::string& what) {
  std::string text = attribute.as_string();
  const auto first = text.find_first_not_of(" \t\r\n");
  text = first == std::string::npos ? "" : text.substr(first, text.find_last_not_of(" \t\r\n") - first + 1);
  double v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size() || !std::isfinite(v)) {
    return MakeError(ErrorCode::kProtocol, "GetStatus: " + what + "='" + TruncateText(text, 40) +
                                               "' is not a finite number");
  }
  return v;
}

}  // namespace

Result<OnvifStatus> ParsePtzStatus(const pugi::xml_document& doc) {
  const pugi::xml_node status = Descendant(SoapBody(doc), "PTZStatus");
  if (!status) return MakeError(ErrorCode::kProtocol, "GetStatus: the reply has no PTZStatus");
  OnvifStatus out;
  const pugi::xml_node position = Child(status, "Position");
  const pugi::xml_node pan_tilt = Child(position, "PanTilt");
  const pugi::xml_node zoom = Child(position, "Zoom");
  if (!pan_tilt || !pan_tilt.attribute("x") || !pan_tilt.attribute("y")) {
    return MakeError(ErrorCode::kProtocol,
                     "GetStatus: PTZStatus/Position needs PanTilt x and y (the driver measures by position)");
  }
  auto x = StatusNumber(pan_tilt.attribute("x"), "PanTilt x");
  if (!x.ok()) return x.error();
  auto y = StatusNumber(pan_tilt.attribute("y"), "PanTilt y");
  if (!y.ok()) return y.error();
  out.pan_tilt_x = *x;
  out.pan_tilt_y = *y;
  out.pan_tilt_space = pan_tilt.attribute("space").as_string();
  if (zoom && zoom.attribute("x")) {
    out.has_zoom = true;
    auto zx = StatusNumber(zoom.attribute("x"), "Zoom x");
    if (!zx.ok()) return zx.error();
    out.zoom_x = *zx;
    out.zoom_space = zoom.attribute("space").as_string();
  }
  const pugi::xml_node move = Child(status, "MoveStatus");
  const std::string pt = XmlText(Child(move, "PanTilt"));
  const std::string z = XmlText(Child(move, "Zoom"));
  out.move_status = "PanTilt=" + (pt.empty() ? std::string("?") : pt) + " Zoom=" + (z.empty() ? std::string("?") : z);
  out.state = MoveStateOf(pt, z);
  return out;
}

OnvifServices ParseServices(const pugi::xml_document& doc) {
  OnvifServices out;
  for (pugi::xml_node service : Descendants(SoapBody(doc), "Service")) {
    const std::string ns = XmlText(Child(service, "Namespace"));
    const std::string xaddr = XmlText(Child(service, "XAddr"));
    if (ns == "http://www.onvif.org/ver10/device/wsdl") {
      out.device = xaddr;
      if (const pugi::xml_node security = Descendant(Child(service, "Capabilities"), "Security")) {
        if (const pugi::xml_attribute a = security.attribute("UsernameToken")) out.username_token = a.as_bool();
        if (const pugi::xml_attribute a = security.attribute("HttpDigest")) out.http_digest = a.as_bool();
      }
    } else if (ns == "http://www.onvif.org/ver10/media/wsdl") {
      out.media = xaddr;
    } else if (ns == "http://www.onvif.org/ver20/ptz/wsdl") {
      out.ptz = xaddr;
    }
  }
  return out;
}

}  // namespace plantshadow
