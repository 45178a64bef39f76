#include "engine/loop/stages.h"

#include "engine/device/device.h"
#include "engine/loop/data.h"
#include "engine/loop/model.h"

namespace hapticd::loop {

// Pass-throughs until their owners wire them in: they write nothing (no fake outputs).
void stage_calibrate(const Model& m, Data& d) { fusion::calibrate_frames(m.fusion, d.fusion, d.glove_frames.data(), d.glove_frame_count); }
void stage_fuse(const Model& m, Data& d) { fusion::fuse_frames(m.fusion, d.fusion); }
void stage_hand(const Model&, Data&) {}
void stage_contact(const Model&, Data&) {}
void stage_force(const Model&, Data&) {}
// Force → servo pulses for every fingertip device (engine/device). The loop's safety state becomes
// the stage's fault bits, so the command is already neutral in the tick a fault appears.
void stage_device(const Model& m, Data& d) {
  device::DeviceData& dd = d.device;
  dd.faults = 0;
  if (d.tracking_lost) dd.faults |= device::kFaultTrackingLost;
  if (d.device_fault) dd.faults |= device::kFaultDriver;
  if (d.devices_neutral) dd.faults |= d.neutral_faults != 0 ? d.neutral_faults : device::kFaultShutdown;
  device::device_step(m.device, dd);
  d.servo = dd.servo;
  d.servo_valid = m.device.count > 0;
}

Pipeline default_pipeline() {
  return Pipeline{{{
      {"calibrate", "engine/fusion", &stage_calibrate, true},
      {"fuse", "engine/fusion", &stage_fuse, true},
      {"hand", "engine/hand", &stage_hand, false},
      {"contact", "engine/contact", &stage_contact, false},
      {"force", "engine/render", &stage_force, false},
      {"device", "engine/device", &stage_device, true},
  }}};
}

}  // namespace hapticd::loop
