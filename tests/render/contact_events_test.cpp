// Contact and grasp events from render outputs built by hand: began/ended order, a switch of entity in
// one tick, a grasp only on a movable object touched by the thumb and another finger, its release.
#include "engine/render/contact_events.h"

#include <gtest/gtest.h>

#include <vector>

#include "engine/contact/contact_world.h"
#include "engine/render/render.h"
#include "tests/contact/test_scenes.h"

namespace hapticd::render {
namespace {

namespace ct = contact::test;
using Kind = ContactEventKind;

constexpr int kTable = 0, kCup = 1, kBall = 2;

struct Events {
  std::unique_ptr<contact::ContactWorld> world;
  std::array<FingerOutput, kNumFingers> out{};
  ContactEventState state;
  ContactEvents events;
  Events() {
    const Vec3 h(0.03, 0.03, 0.03);
    const std::vector<contact::ColliderDesc> cs = {ct::box("table", Vec3(0.5, 0.5, 0.02), Vec3(0, 0, -0.02)),
                                                   ct::box("cup", h, Vec3(0, 0, 0.1), contact::Motion::kDynamic, 0.1),
                                                   ct::box("ball", h, Vec3(0.2, 0, 0.1), contact::Motion::kKinematic)};
    world = std::make_unique<contact::ContactWorld>(cs, contact::WorldParams{});
  }
  // fingers touching: collider per finger, -1 none
  std::vector<ContactEvent> tick(std::array<int, kNumFingers> touching) {
    for (int f = 0; f < kNumFingers; ++f) {
      out[static_cast<size_t>(f)].contact = touching[static_cast<size_t>(f)] >= 0;
      out[static_cast<size_t>(f)].collider = touching[static_cast<size_t>(f)];
    }
    detect_contact_events(out, *world, state, events);
    return {events.events.begin(), events.events.begin() + events.count};
  }
};

void expect_event(const ContactEvent& e, Kind kind, int finger, int collider, int other = -1) {
  EXPECT_EQ(e.kind, kind);
  EXPECT_EQ(e.finger, finger);
  EXPECT_EQ(e.collider, collider);
  EXPECT_EQ(e.other_finger, other);
}

TEST(ContactEvents, ContactBeginsOnceStaysSilentAndEnds) {
  Events t;
  EXPECT_TRUE(t.tick({-1, -1, -1, -1, -1}).empty());
  auto e = t.tick({-1, kTable, -1, -1, -1});
  ASSERT_EQ(e.size(), 1u);
  expect_event(e[0], Kind::kContactBegan, 1, kTable);
  EXPECT_TRUE(t.tick({-1, kTable, -1, -1, -1}).empty());  // staying is the state, not an event
  e = t.tick({-1, -1, -1, -1, -1});
  ASSERT_EQ(e.size(), 1u);
  expect_event(e[0], Kind::kContactEnded, 1, kTable);
}

TEST(ContactEvents, ASwitchOfEntityEndsTheOldBeforeItBeginsTheNew) {
  Events t;
  t.tick({-1, -1, kTable, -1, -1});
  const auto e = t.tick({-1, -1, kBall, -1, -1});
  ASSERT_EQ(e.size(), 2u);
  expect_event(e[0], Kind::kContactEnded, 2, kTable);
  expect_event(e[1], Kind::kContactBegan, 2, kBall);
}

TEST(ContactEvents, AMovableObjectBetweenTheThumbAndAFingerIsHeldUntilEitherLetsGo) {
  Events t;
  auto e = t.tick({kCup, -1, -1, -1, -1});  // thumb alone: touching, not held
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(t.state.held, -1);
  e = t.tick({kCup, -1, kCup, kCup, -1});  // middle and ring close on it: held, the middle named
  ASSERT_EQ(e.size(), 3u);
  expect_event(e[0], Kind::kContactBegan, 2, kCup);
  expect_event(e[1], Kind::kContactBegan, 3, kCup);
  expect_event(e[2], Kind::kGraspBegan, 0, kCup, 2);
  EXPECT_EQ(t.state.held, kCup);
  EXPECT_TRUE(t.tick({kCup, -1, kCup, kCup, -1}).empty());
  e = t.tick({kCup, -1, -1, kCup, -1});  // one finger still on it: still held, no grasp event
  ASSERT_EQ(e.size(), 1u);
  expect_event(e[0], Kind::kContactEnded, 2, kCup);
  e = t.tick({-1, -1, -1, kCup, -1});  // the thumb lets go: released
  ASSERT_EQ(e.size(), 2u);
  expect_event(e[0], Kind::kContactEnded, 0, kCup);
  expect_event(e[1], Kind::kGraspEnded, 0, kCup);
  EXPECT_EQ(t.state.held, -1);
}

TEST(ContactEvents, AStaticEntityIsNeverHeldAndAKinematicOneIs) {
  Events t;
  auto e = t.tick({kTable, kTable, -1, -1, -1});
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(t.state.held, -1);
  e = t.tick({kBall, kBall, -1, -1, -1});  // both move to the kinematic ball in one tick
  ASSERT_EQ(e.size(), 5u);
  expect_event(e[4], Kind::kGraspBegan, 0, kBall, 1);
  e = t.tick({kCup, kCup, -1, -1, -1});  // to the cup: the ball's grasp ends before the cup's begins
  ASSERT_EQ(e.size(), 6u);
  expect_event(e[4], Kind::kGraspEnded, 0, kBall);
  expect_event(e[5], Kind::kGraspBegan, 0, kCup, 1);
}

TEST(ContactEvents, EveryFingerSwitchingAndAGraspChangeFitTheBound) {
  Events t;
  t.tick({kBall, kBall, kBall, kBall, kBall});
  const auto e = t.tick({kCup, kCup, kCup, kCup, kCup});
  EXPECT_EQ(static_cast<int>(e.size()), kMaxContactEventsPerTick);
}

}  // namespace
}  // namespace hapticd::render
