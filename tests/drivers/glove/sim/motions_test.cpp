#include <gtest/gtest.h>

#include "drivers/glove/sim/motions.h"
#include "engine/core/error.h"
#include "engine/hand/kinematics.h"

namespace hapticd::glove::sim {
namespace {

using hand::Dof;

const hand::HandModel& model() {
  static const hand::HandModel m = hand::make_hand_model(hand::HandParams{});
  return m;
}

const char* const kAll[] = {"still",         "calib_flat",      "calib_pinch",    "eight_fixed", "eight_follow",
                            "index_flexion", "index_abduction", "grasp_rotation", "random"};

TEST(Motions, EveryMotionIsWithinLimitsAndStartsAndEndsAtRest) {
  for (const char* name : kAll) {
    const MotionPtr m = make_motion(name, model());
    const double T = m->duration_s();
    ASSERT_GT(T, 0.0) << name;
    MotionSample a, b;
    for (double t = 0.0; t <= T; t += 0.01) {
      m->sample(t, a);
      for (size_t j = 0; j < a.q.rad.size(); ++j) {
        EXPECT_GE(a.q.rad[j], model().limits[j].lo - 1e-12)
            << name << " joint " << hand::joint_name(static_cast<int>(j)) << " t " << t;
        EXPECT_LE(a.q.rad[j], model().limits[j].hi + 1e-12)
            << name << " joint " << hand::joint_name(static_cast<int>(j)) << " t " << t;
      }
      // DIP = 0.88·PIP on every finger
      for (int f = 1; f < kNumFingers; ++f)
        EXPECT_NEAR(a.q(static_cast<Finger>(f), Dof::kDistalFlexion),
                    0.88 * a.q(static_cast<Finger>(f), Dof::kMiddleFlexion), 1e-12);
    }
    // at rest at both ends: no change over the first and last 10 ms
    for (double t0 : {0.0, T - 0.01}) {
      m->sample(t0, a);
      m->sample(t0 + 0.01, b);
      EXPECT_LT((a.X_WP.translation() - b.X_WP.translation()).norm(), 1e-6) << name;
      EXPECT_LT(Eigen::AngleAxisd(a.X_WP.linear().transpose() * b.X_WP.linear()).angle(), 1e-5) << name;
      for (size_t j = 0; j < a.q.rad.size(); ++j) EXPECT_NEAR(a.q.rad[j], b.q.rad[j], 1e-5) << name;
    }
  }
}

TEST(Motions, EightPathIs90cmLongAndOrientationFollowsOrNot) {
  for (const char* name : {"eight_fixed", "eight_follow"}) {
    const MotionPtr m = make_motion(name, model());
    MotionSample a, b;
    m->sample(0.0, a);
    double length = 0.0, max_turn = 0.0;
    const Mat3 R0 = a.X_WP.linear();
    for (double t = 1e-3; t <= m->duration_s(); t += 1e-3) {
      m->sample(t, b);
      length += (b.X_WP.translation() - a.X_WP.translation()).norm();
      max_turn = std::max(max_turn, Eigen::AngleAxisd(R0.transpose() * b.X_WP.linear()).angle());
      EXPECT_NEAR(b.X_WP.translation().z(), a.X_WP.translation().z(), 1e-12);  // a horizontal path
      a = b;
    }
    EXPECT_NEAR(length, 0.90, 1e-3) << name;
    EXPECT_LT(
        (a.X_WP.translation() - make_motion("still", model())->duration_s() * Vec3::Zero() - Vec3(0, 0.3, 1.0)).norm(),
        1e-9);
    if (std::string(name) == "eight_fixed") {
      EXPECT_LT(max_turn, 1e-12);
    } else {
      EXPECT_GT(rad_to_deg(max_turn), 60.0);  // ±270° of tangent turn × 1/3
    }
  }
}

TEST(Motions, IndexCyclesMoveTheFingertipAsIntended) {
  const MotionPtr flex = make_motion("index_flexion", model());
  const MotionPtr abd = make_motion("index_abduction", model());
  double max_pip = 0, max_abd = 0, min_abd = 0;
  MotionSample s;
  for (double t = 0; t <= flex->duration_s(); t += 0.005) {
    flex->sample(t, s);
    max_pip = std::max(max_pip, s.q(Finger::kIndex, Dof::kMiddleFlexion));
    abd->sample(t, s);
    max_abd = std::max(max_abd, s.q(Finger::kIndex, Dof::kBaseAbduction));
    min_abd = std::min(min_abd, s.q(Finger::kIndex, Dof::kBaseAbduction));
  }
  EXPECT_NEAR(rad_to_deg(max_pip), 70.0, 0.01);
  EXPECT_NEAR(rad_to_deg(max_abd), 20.0, 0.05);
  EXPECT_NEAR(rad_to_deg(min_abd), -20.0, 0.05);
}

TEST(Motions, PinchPosesBringTheFingertipsTogether) {
  for (int f = 1; f < kNumFingers; ++f) {
    const auto F = static_cast<Finger>(f);
    const hand::JointAngles q = pinch_pose(model(), F);
    const double gap = (hand::fingertip_P(model(), q, Finger::kThumb) - hand::fingertip_P(model(), q, F)).norm();
    EXPECT_LT(gap, 1e-4) << kFingerNames[static_cast<size_t>(f)];
    EXPECT_NEAR(q(Finger::kThumb, Dof::kDistalFlexion), 0.77 * q(Finger::kThumb, Dof::kMiddleFlexion), 1e-12);
  }
  // and the calibration motion holds each pinch for 1.5 s
  const MotionPtr m = make_motion("calib_pinch", model());
  MotionSample s;
  int touching = 0;
  for (double t = 0; t <= m->duration_s(); t += 0.01) {
    m->sample(t, s);
    double best = 1e9;
    for (int f = 1; f < kNumFingers; ++f)
      best = std::min(best, (hand::fingertip_P(model(), s.q, Finger::kThumb) -
                             hand::fingertip_P(model(), s.q, static_cast<Finger>(f)))
                                .norm());
    touching += best < 1e-4;
  }
  EXPECT_GE(touching, 4 * 150 - 4);  // 1.5 s holds (plus the flat ends of the eased moves)
  EXPECT_LE(touching, 4 * 200);
  // left hand as well
  hand::HandParams lp;
  lp.side = HandSide::kLeft;
  const hand::HandModel left = hand::make_hand_model(lp);
  const hand::JointAngles ql = pinch_pose(left, Finger::kIndex);
  EXPECT_LT((hand::fingertip_P(left, ql, Finger::kThumb) - hand::fingertip_P(left, ql, Finger::kIndex)).norm(), 1e-4);
}

TEST(Motions, SequencesJoinSmoothly) {
  const MotionPtr seq = make_motion("calib_flat+eight_fixed+grasp_rotation", model());
  const MotionPtr a = make_motion("calib_flat", model());
  const MotionPtr b = make_motion("eight_fixed", model());
  const MotionPtr c = make_motion("grasp_rotation", model());
  EXPECT_NEAR(seq->duration_s(), a->duration_s() + b->duration_s() + c->duration_s() + 2.0, 1e-12);
  MotionSample s, prev;
  seq->sample(0.0, prev);
  double max_jump = 0.0;
  for (double t = 1e-3; t <= seq->duration_s(); t += 1e-3) {
    seq->sample(t, s);
    for (size_t j = 0; j < s.q.rad.size(); ++j) max_jump = std::max(max_jump, std::abs(s.q.rad[j] - prev.q.rad[j]));
    prev = s;
  }
  EXPECT_LT(rad_to_deg(max_jump), 0.2);  // no step: at most 0.2° per millisecond
  // inside a part the sequence is that part
  MotionSample x, y;
  seq->sample(a->duration_s() + 1.0 + 4.0, x);
  b->sample(4.0, y);
  EXPECT_TRUE(x.X_WP.isApprox(y.X_WP));
}

TEST(Motions, RandomIsSeeded) {
  MotionParams p1, p2;
  p1.seed = 1;
  p2.seed = 2;
  MotionSample a, b, c;
  make_motion("random", model(), p1)->sample(5.0, a);
  make_motion("random", model(), p1)->sample(5.0, b);
  make_motion("random", model(), p2)->sample(5.0, c);
  EXPECT_EQ(a.q.rad, b.q.rad);
  EXPECT_NE(a.q.rad, c.q.rad);
}

TEST(Motions, UnknownNameIsAnInputError) {
  EXPECT_THROW(make_motion("jump", model()), InputError);
  EXPECT_THROW(make_motion("still+", model()), InputError);
}

TEST(Motions, EightUnitLength) {
  // Gerono lemniscate x = sin s, y = ½ sin 2s: length ≈ 6.0972
  EXPECT_NEAR(eight_unit_length(), 6.0972, 1e-3);
}

}  // namespace
}  // namespace hapticd::glove::sim
