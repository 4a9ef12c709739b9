#include "plantshadow/camera/emulator/personality.h"

namespace plantshadow {
namespace {

std::vector<Personality> MakePersonalities() {
  using Mode = EmulatorBehaviour::MoveStatusMode;
  std::vector<Personality> out;
  out.push_back({"blocking", false, {}});

  Personality axis_vapix{"axis-m5525e-vapix", false, {}};
  axis_vapix.behaviour.newest_command_wins = true;
  axis_vapix.behaviour.motion_start_delay_s = 0.3;
  axis_vapix.behaviour.vapix_pan_range_checked = true;
  out.push_back(axis_vapix);

  Personality axis_onvif{"axis-onvif", true, {}};
  axis_onvif.behaviour.newest_command_wins = true;
  axis_onvif.behaviour.motion_start_delay_s = 0.6;
  axis_onvif.behaviour.empty_post_status = 400;
  axis_onvif.behaviour.fault_http_status = 500;
  axis_onvif.behaviour.nested_fault_subcodes = true;
  axis_onvif.behaviour.advertise_username_token = true;
  out.push_back(axis_onvif);

  Personality generic{"generic-onvif", true, {}};
  generic.behaviour.newest_command_wins = true;
  generic.behaviour.motion_start_delay_s = 0.3;
  generic.behaviour.move_status = Mode::kUnknown;
  generic.behaviour.status_in_default_space = true;
  generic.behaviour.tilt_max_deg = 20;
  generic.behaviour.whitespace_in_uris = true;
  generic.behaviour.zoom_in_status = false;
  out.push_back(generic);

  Personality strict{"strict-onvif", true, {}};
  strict.behaviour.newest_command_wins = true;
  strict.behaviour.motion_start_delay_s = 1.0;
  strict.behaviour.empty_post_status = 500;
  strict.behaviour.fault_http_status = 500;
  strict.behaviour.nested_fault_subcodes = true;
  strict.behaviour.move_status = Mode::kAbsent;
  strict.behaviour.advertise_username_token = true;
  strict.behaviour.ws_security_only = true;
  out.push_back(strict);

  Personality digest{"digest-onvif", true, {}};
  digest.behaviour.newest_command_wins = true;
  digest.behaviour.motion_start_delay_s = 0.6;
  digest.behaviour.empty_post_status = 400;
  digest.behaviour.fault_http_status = 500;
  digest.behaviour.nested_fault_subcodes = true;
  digest.behaviour.http_digest_only = true;
  digest.behaviour.digest_algorithm = "SHA-256";
  digest.behaviour.digest_nonce_lifetime_s = 2.0;
  out.push_back(digest);
  return out;
}

}  // namespace

const std::vector<Personality>& Personalities() {
  static const std::vector<Personality> personalities = MakePersonalities();
  return personalities;
}

Result<Personality> FindPersonality(const std::string& name) {
  std::string names;
  for (const Personality& p : Personalities()) {
    if (p.name == name) return p;
    names += (names.empty() ? "" : ", ") + p.name;
  }
  return MakeError(ErrorCode::kInvalidArgument, "--personality '" + name + "': expected one of " + names);
}

}  // namespace plantshadow
