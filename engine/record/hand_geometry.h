// The hand model's geometry in resolved.json ("hand.geometry"): what forward kinematics needs to rebuild
// every segment and OpenXR joint from a recording's joint angles and palm pose (mcap_export's tf), in
// the palm frame P, metres and unit quaternions (w, x, y, z):
//   {"palm_centre_m": [x,y,z], "palm_radius_m": r, "wrist_radius_m": r,
//    "digits": [{"finger": "thumb", "cmc_m": [..], "base_m": [..], "q_PB_wxyz": [..], "length_m": [3],
//                "metacarpal_radius_m": r, "radius_m": [4]}, ... 5 digits]}
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "engine/hand/hand_model.h"

namespace hapticd::record {

nlohmann::ordered_json hand_geometry_json(const hand::HandModel& model);
// A model holding only the side and the geometry (enough for hand::forward_kinematics); throws
// InputError naming the field that is missing or malformed. `where` names the file for the message.
hand::HandModel hand_geometry_from_json(const nlohmann::json& geometry, HandSide side, const std::string& where);

}  // namespace hapticd::record
