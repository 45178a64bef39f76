#include "engine/render/contact_events.h"

#include "engine/contact/contact_world.h"
#include "engine/render/render.h"

namespace hapticd::render {

namespace {

void push(ContactEvents& e, ContactEventKind kind, int finger, int other, int collider) noexcept {
  if (e.count >= kMaxContactEventsPerTick) return;  // cannot happen: the bound above counts every case
  e.events[static_cast<size_t>(e.count++)] = {kind, static_cast<int8_t>(finger), static_cast<int8_t>(other),
                                              static_cast<int16_t>(collider)};
}

}  // namespace

void detect_contact_events(const std::array<FingerOutput, kNumFingers>& out, const contact::ContactWorld& world,
                           ContactEventState& state, ContactEvents& events) noexcept {
  events.count = 0;
  std::array<int, kNumFingers> touching{};
  for (int f = 0; f < kNumFingers; ++f) {
    const FingerOutput& o = out[static_cast<size_t>(f)];
    touching[static_cast<size_t>(f)] = o.contact && o.collider >= 0 ? o.collider : -1;
    const int before = state.touching[static_cast<size_t>(f)], now = touching[static_cast<size_t>(f)];
    if (now == before) continue;
    if (before >= 0) push(events, ContactEventKind::kContactEnded, f, -1, before);
    if (now >= 0) push(events, ContactEventKind::kContactBegan, f, -1, now);
    state.touching[static_cast<size_t>(f)] = now;
  }
  constexpr auto kThumb = static_cast<size_t>(Finger::kThumb);
  int held = -1, other = -1;
  const int by_thumb = touching[kThumb];
  if (by_thumb >= 0 && world.motion(by_thumb) != contact::Motion::kStatic)
    for (int f = 1; f < kNumFingers && held < 0; ++f)
      if (touching[static_cast<size_t>(f)] == by_thumb) {
        held = by_thumb;
        other = f;
      }
  if (held == state.held) return;
  if (state.held >= 0) push(events, ContactEventKind::kGraspEnded, static_cast<int>(kThumb), -1, state.held);
  if (held >= 0) push(events, ContactEventKind::kGraspBegan, static_cast<int>(kThumb), other, held);
  state.held = held;
}

}  // namespace hapticd::render
