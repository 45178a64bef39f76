// The glove's sensor layouts: their ids, names (the scene's `hand.sensor_layout`) and sensor counts,
// declared once here and read by the scene parser, the fusion model's size and the calibration files.
// The sensors themselves (segments, mounts) are built by make_layout() in hand_model.h; a test checks
// that it builds kLayouts[i].sensor_count sensors for every layout.
//
// Header-only: engine/scene includes it without linking engine/hand.
#pragma once

#include <array>
#include <cstddef>

namespace hapticd::hand {

enum class LayoutId : int { kPaper12 = 0, kDevices11 = 1, kPrototype6 = 2, kPrototype5 = 3 };

struct LayoutDecl {
  LayoutId id;
  const char* name;
  int sensor_count;
  bool fingertip_devices;  // the middle sensors of the sensed digits ride on fingertip devices
};

// Indexed by LayoutId.
inline constexpr std::array<LayoutDecl, 4> kLayouts = {{
    {LayoutId::kPaper12, "paper-12", 12, false},       // paper §III-B: palm + thumb 3 + 4 fingers × 2
    {LayoutId::kDevices11, "devices-11", 11, true},    // with devices: no sensor on the thumb's distal phalanx
    {LayoutId::kPrototype6, "prototype-6", 6, false},  // palm, thumb 3, index 2
    {LayoutId::kPrototype5, "prototype-5", 5, true},   // prototype-6 with devices
}};

inline constexpr std::array<const char*, kLayouts.size()> kLayoutNames = [] {
  std::array<const char*, kLayouts.size()> names{};
  for (std::size_t i = 0; i < kLayouts.size(); ++i) names[i] = kLayouts[i].name;
  return names;
}();

constexpr const LayoutDecl& layout_decl(LayoutId id) { return kLayouts[static_cast<std::size_t>(id)]; }

static_assert([] {
  for (std::size_t i = 0; i < kLayouts.size(); ++i)
    if (static_cast<std::size_t>(kLayouts[i].id) != i) return false;
  return true;
}());

}  // namespace hapticd::hand
