// The servo command: what the loop's device stage computes and every fingertip-device driver writes.
// Engine-side so that engine/device and engine/loop need nothing from drivers/.
#pragma once

#include <array>
#include <cstdint>

namespace hapticd::device {

inline constexpr int kMaxDevices = 5;       // one per finger at most
inline constexpr int kServosPerDevice = 3;  // the 3-wire platform

// One command for every device: servo pulse widths in microseconds.
// write() is called every loop tick; the pulses change only once per servo frame (50 Hz) or at once on
// neutral. `frame` counts those changes, so a driver can send a frame only when it is new.
struct ServoCommand {
  uint8_t device_count = 0;
  std::array<std::array<uint16_t, kServosPerDevice>, kMaxDevices> pulse_us{};
  uint32_t frame = 0;    // increments whenever pulse_us is recomputed (servo frame or neutral)
  bool neutral = false;  // every device is at its calibrated neutral (fault, bad input, shutdown)
};

}  // namespace hapticd::device
