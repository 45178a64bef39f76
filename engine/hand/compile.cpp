#include "engine/hand/compile.h"

#include "engine/hand/heading_constraint.h"

namespace hapticd::hand {

HandModel model_from_scene(const scene::HandSpec& h) {
  HandParams p;
  p.side = h.side;
  p.hand_length_m = h.hand_length_m;
  p.hand_breadth_m = h.hand_breadth_m;
  p.layout = h.sensor_layout;
  for (std::size_t f = 0; f < kNumFingers; ++f) {
    const std::vector<double>& L = h.link_lengths_m[f];
    // thumb: metacarpal, proximal, distal; fingers: metacarpal (fixed in the palm), proximal, middle, distal
    const std::size_t skip = L.size() == 4 ? 1 : 0;
    for (std::size_t k = 0; k + skip < L.size() && k < kSegmentsPerDigit; ++k) p.length_override_m[f][k] = L[k + skip];
  }
  return make_hand_model(p);
}

Compiled compile(const scene::HandSpec& h) {
  Compiled c;
  c.model = model_from_scene(h);
  if (!h.calibration_file.empty()) {
    c.calibration = read_calibration_json(h.calibration_file);
    apply_calibration(c.model, *c.calibration);
  }
  c.p_W_wrist_anchor = h.X_WA.p_m;
  c.joint_heading_tau_s =
      h.joint_heading_tau_s ? *h.joint_heading_tau_s : default_joint_heading_tau_s(c.model.layout.id);
  c.tracker.enabled = h.tracker.enabled;
  c.tracker.X_TP = h.tracker.X_TP.pose();
  c.tracker.latency_s = h.tracker.latency_s;
  c.tracker.tau_s = h.tracker.tau_s;
  c.tracker.timeout_s = h.tracker.timeout_s;
  return c;
}

}  // namespace hapticd::hand
