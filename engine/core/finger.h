// Digits of the hand, in the order used by every per-finger array of the project.
#pragma once

#include <array>
#include <string_view>

namespace hapticd {

enum class Finger : int { kThumb = 0, kIndex = 1, kMiddle = 2, kRing = 3, kLittle = 4 };
inline constexpr int kNumFingers = 5;

// Lower-case names as used in scene files, topic names and logs (OpenXR spelling).
inline constexpr std::array<std::string_view, kNumFingers> kFingerNames = {"thumb", "index", "middle", "ring",
                                                                           "little"};

enum class HandSide : int { kLeft = 0, kRight = 1 };

}  // namespace hapticd
