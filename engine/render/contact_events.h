// Contact and grasp events, Unity-style (OnCollisionEnter / OnCollisionExit), from each tick's render
// output: a finger's contact with an entity began or ended, and an object came to be held between the
// thumb and another finger, or was released. "Stay" is the state itself (FingerOutput::contact and
// ::collider, HandState in_contact), so it is not an event. Allocation-free; called by render_fingers.
//
// Rules (engine/render/README.md "Contact events"):
//   touching(f) = out[f].contact ? out[f].collider : -1 (the main touched collider after the release
//   hysteresis). A change of touching(f) ends the contact with the old collider (kContactEnded), then
//   begins the one with the new (kContactBegan), in that order, in the same tick.
//   held = the thumb's collider when it is not static and at least one other finger touches it too
//   (a static table pressed by two fingers is not held). A change of held ends the old
//   grasp (kGraspEnded), then begins the new (kGraspBegan); a grasp event's finger is the thumb and
//   other_finger the first other finger on the object.
#pragma once

#include <array>
#include <cstdint>

#include "engine/core/finger.h"

namespace hapticd::contact {
class ContactWorld;
}

namespace hapticd::render {

struct FingerOutput;

enum class ContactEventKind : uint8_t { kContactBegan = 1, kContactEnded = 2, kGraspBegan = 3, kGraspEnded = 4 };

struct ContactEvent {
  ContactEventKind kind = ContactEventKind::kContactBegan;
  int8_t finger = 0;         // Finger index; the thumb for grasp events
  int8_t other_finger = -1;  // grasp events: the first other finger on the object; -1 otherwise
  int16_t collider = -1;     // the entity's collider (ContactWorld::name)
};

// At most: every finger ends one contact and begins another, and a grasp ends and another begins.
inline constexpr int kMaxContactEventsPerTick = 2 * kNumFingers + 2;

struct ContactEventState {
  std::array<int, kNumFingers> touching{-1, -1, -1, -1, -1};
  int held = -1;
};

struct ContactEvents {
  int count = 0;  // this tick's events, in the order above
  std::array<ContactEvent, kMaxContactEventsPerTick> events{};
};

// This tick's events from the fingers' outputs; updates `state`.
void detect_contact_events(const std::array<FingerOutput, kNumFingers>& out, const contact::ContactWorld& world,
                           ContactEventState& state, ContactEvents& events) noexcept;

}  // namespace hapticd::render
