#include "plantshadow/camera/onvif/onvif_soap.h"

#include <gtest/gtest.h>

namespace plantshadow {
namespace {

std::string Wrap(const std::string& body) {
  return "<?xml version=\"1.0\"?><env:Envelope xmlns:env=\"http://www.w3.org/2003/05/soap-envelope\" "
         "xmlns:tt=\"http://www.onvif.org/ver10/schema\" xmlns:tptz=\"http://www.onvif.org/ver20/ptz/wsdl\" "
         "xmlns:trt=\"http://www.onvif.org/ver10/media/wsdl\"><env:Body>" +
         body + "</env:Body></env:Envelope>";
}

TEST(OnvifSoap, FaultsAreTypedAuthOrCamera) {
  const std::string auth = Wrap(
      "<env:Fault><env:Code><env:Value>env:Sender</env:Value><env:Subcode><env:Value>ter:NotAuthorized</env:Value>"
      "</env:Subcode></env:Code><env:Reason><env:Text xml:lang=\"en\">Sender not authorized</env:Text></env:Reason>"
      "</env:Fault>");
  auto r = ParseSoapReply(auth, "GetProfiles");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kAuth);
  EXPECT_NE(r.error().message.find("Sender not authorized"), std::string::npos);
  auto other = ParseSoapReply(Wrap("<env:Fault><env:Code><env:Value>env:Receiver</env:Value></env:Code></env:Fault>"),
                              "AbsoluteMove");
  ASSERT_FALSE(other.ok());
  EXPECT_EQ(other.error().code, ErrorCode::kCamera);
  EXPECT_EQ(ParseSoapReply("<html>", "x").error().code, ErrorCode::kProtocol);
  EXPECT_EQ(ParseSoapReply("<a/>", "x").error().code, ErrorCode::kProtocol);
}

TEST(OnvifSoap, ReadsProfilesOptionsAndStatusWithAnyPrefix) {
  auto profiles = ParseSoapReply(
      Wrap("<trt:GetProfilesResponse><trt:Profiles token=\"p0\"><tt:Name>a</tt:Name></trt:Profiles>"
           "<trt:Profiles token=\"p1\"><tt:PTZConfiguration token=\"ptz1\"/></trt:Profiles>"
           "</trt:GetProfilesResponse>"),
      "GetProfiles");
  ASSERT_TRUE(profiles.ok());
  auto list = ParseProfiles(**profiles);
  ASSERT_TRUE(list.ok());
  ASSERT_EQ(list->size(), 2u);
  EXPECT_EQ((*list)[1].token, "p1");
  EXPECT_EQ((*list)[1].ptz_configuration_token, "ptz1");
  EXPECT_TRUE((*list)[0].ptz_configuration_token.empty());

  auto options = ParseSoapReply(
      Wrap("<tptz:GetConfigurationOptionsResponse><tptz:PTZConfigurationOptions><tt:Spaces>"
           "<tt:AbsolutePanTiltPositionSpace><tt:URI>" + std::string(kPanTiltGenericSpace) +
           "</tt:URI><tt:XRange><tt:Min>-1</tt:Min><tt:Max>1</tt:Max></tt:XRange>"
           "<tt:YRange><tt:Min>-1</tt:Min><tt:Max>1</tt:Max></tt:YRange></tt:AbsolutePanTiltPositionSpace>"
           "<tt:AbsoluteZoomPositionSpace><tt:URI>" + kZoomGenericSpace +
           "</tt:URI><tt:XRange><tt:Min>0</tt:Min><tt:Max>1</tt:Max></tt:XRange></tt:AbsoluteZoomPositionSpace>"
           "</tt:Spaces></tptz:PTZConfigurationOptions></tptz:GetConfigurationOptionsResponse>"),
      "GetConfigurationOptions");
  ASSERT_TRUE(options.ok());
  auto parsed = ParsePtzConfigurationOptions(**options);
  ASSERT_TRUE(parsed.ok());
  ASSERT_EQ(parsed->pan_tilt_spaces.size(), 1u);
  EXPECT_EQ(parsed->pan_tilt_spaces[0].uri, kPanTiltGenericSpace);
  EXPECT_DOUBLE_EQ(parsed->pan_tilt_spaces[0].y.min, -1);
  ASSERT_EQ(parsed->zoom_spaces.size(), 1u);
  EXPECT_DOUBLE_EQ(parsed->zoom_spaces[0].x.max, 1);

  auto status = ParseSoapReply(
      Wrap("<tptz:GetStatusResponse><tptz:PTZStatus><tt:Position><tt:PanTilt x=\"12.5\" y=\"-30\" space=\"" +
           std::string(kPanTiltSphericalDegrees) +
           "\"/><tt:Zoom x=\"0.25\"/></tt:Position><tt:MoveStatus><tt:PanTilt>MOVING</tt:PanTilt>"
           "<tt:Zoom>IDLE</tt:Zoom></tt:MoveStatus></tptz:PTZStatus></tptz:GetStatusResponse>"),
      "GetStatus");
  ASSERT_TRUE(status.ok());
  auto s = ParsePtzStatus(**status);
  ASSERT_TRUE(s.ok());
  EXPECT_DOUBLE_EQ(s->pan_tilt_x, 12.5);
  EXPECT_DOUBLE_EQ(s->pan_tilt_y, -30);
  EXPECT_DOUBLE_EQ(s->zoom_x, 0.25);
  EXPECT_TRUE(s->has_zoom);
  EXPECT_EQ(s->state, OnvifMoveState::kMoving);
  EXPECT_EQ(s->pan_tilt_space, kPanTiltSphericalDegrees);
  auto missing = ParseSoapReply(Wrap("<tptz:GetStatusResponse><tptz:PTZStatus/></tptz:GetStatusResponse>"), "x");
  EXPECT_EQ(ParsePtzStatus(**missing).error().code, ErrorCode::kProtocol);
  // pugixml reads "abc" as 0 and "nan" as NaN: refused, never taken for a position.
  for (const char* bad : {"abc", "nan", "inf", "", "1e999"}) {
    auto reply = ParseSoapReply(Wrap("<tptz:GetStatusResponse><tptz:PTZStatus><tt:Position><tt:PanTilt x=\"" +
                                     std::string(bad) + "\" y=\"0.5\"/></tt:Position></tptz:PTZStatus>"
                                     "</tptz:GetStatusResponse>"),
                                "GetStatus");
    ASSERT_TRUE(reply.ok());
    auto parsed_bad = ParsePtzStatus(**reply);
    ASSERT_FALSE(parsed_bad.ok()) << bad;
    EXPECT_NE(parsed_bad.error().message.find("PanTilt x='" + std::string(bad) + "' is not a finite number"),
              std::string::npos)
        << parsed_bad.error().message;
  }
}

// A pan-tilt-only camera (no Zoom), MoveStatus UNKNOWN or absent, whitespace around
// the text (XML Schema collapses it): read, not refused.
TEST(OnvifSoapTest, StatusWithoutZoomAndWithUnknownOrNoMoveStatus) {
  for (const std::string& move : {std::string("<tt:MoveStatus><tt:PanTilt> UNKNOWN\n</tt:PanTilt></tt:MoveStatus>"),
                                 std::string()}) {
    auto reply = ParseSoapReply(Wrap("<tptz:GetStatusResponse><tptz:PTZStatus><tt:Position><tt:PanTilt x=\"0.5\" "
                                     "y=\"-0.25\"/></tt:Position>" +
                                     move + "<tt:UtcTime>2026-12-17T16:20:05Z</tt:UtcTime></tptz:PTZStatus>"
                                            "</tptz:GetStatusResponse>"),
                                "GetStatus");
    ASSERT_TRUE(reply.ok());
    auto s = ParsePtzStatus(**reply);
    ASSERT_TRUE(s.ok()) << s.error().ToString();
    EXPECT_FALSE(s->has_zoom);
    EXPECT_EQ(s->state, OnvifMoveState::kUnknown);
    EXPECT_DOUBLE_EQ(s->pan_tilt_y, -0.25);
  }
  auto idle = ParseSoapReply(Wrap("<tptz:GetStatusResponse><tptz:PTZStatus><tt:Position><tt:PanTilt x=\"0\" y=\"0\"/>"
                                  "</tt:Position><tt:MoveStatus><tt:PanTilt>IDLE</tt:PanTilt></tt:MoveStatus>"
                                  "</tptz:PTZStatus></tptz:GetStatusResponse>"),
                             "GetStatus");
  EXPECT_EQ(ParsePtzStatus(**idle)->state, OnvifMoveState::kIdle);
}

TEST(OnvifSoapTest, FaultNamesCodeSubcodesAndReasonAndServicesAreTrimmed) {
  auto fault = ParseSoapReply(
      Wrap("<env:Fault xmlns:env=\"http://www.w3.org/2003/05/soap-envelope\"><env:Code><env:Value>env:Sender"
           "</env:Value><env:Subcode><env:Value>ter:InvalidArgVal</env:Value><env:Subcode><env:Value>"
           "ter:InvalidPosition</env:Value></env:Subcode></env:Subcode></env:Code><env:Reason><env:Text "
           "xml:lang=\"en\"> out of range </env:Text></env:Reason></env:Fault>"),
      "AbsoluteMove");
  ASSERT_FALSE(fault.ok());
  EXPECT_EQ(fault.error().code, ErrorCode::kCamera);
  EXPECT_NE(fault.error().message.find("env:Sender / ter:InvalidArgVal / ter:InvalidPosition 'out of range'"),
            std::string::npos)
      << fault.error().message;
  auto services = ParseSoapReply(
      Wrap("<tds:GetServicesResponse><tds:Service><tds:Namespace>http://www.onvif.org/ver10/device/wsdl"
           "</tds:Namespace><tds:XAddr>\n  http://h/onvif/device_service\n</tds:XAddr><tds:Capabilities>"
           "<tds:Capabilities><tds:Security UsernameToken=\"true\" HttpDigest=\"false\"/></tds:Capabilities>"
           "</tds:Capabilities></tds:Service><tds:Service><tds:Namespace>http://www.onvif.org/ver20/ptz/wsdl"
           "</tds:Namespace><tds:XAddr> http://h/onvif/ptz_service </tds:XAddr></tds:Service>"
           "</tds:GetServicesResponse>"),
      "GetServices");
  ASSERT_TRUE(services.ok());
  const OnvifServices parsed = ParseServices(**services);
  EXPECT_EQ(parsed.device, "http://h/onvif/device_service");
  EXPECT_EQ(parsed.ptz, "http://h/onvif/ptz_service");
  EXPECT_EQ(parsed.media, "");
  EXPECT_EQ(parsed.username_token, std::optional<bool>(true));
  EXPECT_EQ(parsed.http_digest, std::optional<bool>(false));
}

}  // namespace
}  // namespace plantshadow
