#include "engine/loop/stages.h"

#include "engine/loop/data.h"
#include "engine/loop/model.h"

namespace hapticd::loop {

// Pass-throughs until their owners wire them in: they write nothing (no fake outputs).
void stage_calibrate(const Model& m, Data& d) { fusion::calibrate_frames(m.fusion, d.fusion, d.glove_frames.data(), d.glove_frame_count); }
void stage_fuse(const Model& m, Data& d) { fusion::fuse_frames(m.fusion, d.fusion); }
void stage_hand(const Model&, Data&) {}
void stage_contact(const Model&, Data&) {}
void stage_force(const Model&, Data&) {}
void stage_device(const Model&, Data&) {}

Pipeline default_pipeline() {
  return Pipeline{{{
      {"calibrate", "engine/fusion", &stage_calibrate, true},
      {"fuse", "engine/fusion", &stage_fuse, true},
      {"hand", "engine/hand", &stage_hand, false},
      {"contact", "engine/contact", &stage_contact, false},
      {"force", "engine/render", &stage_force, false},
      {"device", "engine/device", &stage_device, false},
  }}};
}

}  // namespace hapticd::loop
