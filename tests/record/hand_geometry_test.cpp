// resolved.json hand.geometry: written from a hand model and read back, forward kinematics of the copy
// places every OpenXR joint where the original does (both sides, user lengths); a malformed field is
// refused naming the file and the field.
#include "engine/record/hand_geometry.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/hand/kinematics.h"

namespace hapticd::record {
namespace {

hand::JointAngles some_pose() {
  hand::JointAngles q;
  for (int j = 0; j < hand::kNumJoints; ++j) q.rad[static_cast<size_t>(j)] = 0.05 * (j % 7) - 0.1;
  return q;
}

TEST(HandGeometryJson, TheCopyPlacesEveryOpenXrJointWhereTheModelDoes) {
  for (const HandSide side : {HandSide::kRight, HandSide::kLeft}) {
    hand::HandParams p;
    p.side = side;
    p.hand_length_m = 0.201;
    p.length_override_m[1] = {0.047, 0.027, 0.021};
    const hand::HandModel model = hand::make_hand_model(p);
    // through text, as a recording holds it
    const nlohmann::json j = nlohmann::json::parse(hand_geometry_json(model).dump());
    const hand::HandModel copy = hand_geometry_from_json(j, side, "resolved.json");
    hand::HandPose a, b;
    hand::forward_kinematics(model, some_pose(), a);
    hand::forward_kinematics(copy, some_pose(), b);
    for (int x = 0; x < hand::kNumXrJoints; ++x) {
      EXPECT_TRUE(a.X_P_xr[static_cast<size_t>(x)].isApprox(b.X_P_xr[static_cast<size_t>(x)], 1e-15)) << x;
      EXPECT_EQ(a.xr_radius_m[static_cast<size_t>(x)], b.xr_radius_m[static_cast<size_t>(x)]) << x;
    }
  }
}

TEST(HandGeometryJson, AMalformedFieldIsRefusedNamingTheFileAndTheField) {
  const hand::HandModel model = hand::make_hand_model(hand::HandParams{});
  nlohmann::json j = nlohmann::json::parse(hand_geometry_json(model).dump());
  j["digits"][2]["length_m"] = {0.04, 0.03};
  try {
    hand_geometry_from_json(j, HandSide::kRight, "run/resolved.json");
    FAIL() << "accepted two lengths";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("run/resolved.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("length_m"), std::string::npos) << e.what();
  }
  j = nlohmann::json::parse(hand_geometry_json(model).dump());
  j["digits"][0]["q_PB_wxyz"] = {2.0, 0.0, 0.0, 0.0};
  EXPECT_THROW(hand_geometry_from_json(j, HandSide::kRight, "r.json"), InputError);
  j.erase("palm_centre_m");
  EXPECT_THROW(hand_geometry_from_json(j, HandSide::kRight, "r.json"), InputError);
}

}  // namespace
}  // namespace hapticd::record
