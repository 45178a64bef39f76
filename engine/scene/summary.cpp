#include <sstream>

#include "engine/scene/scene.h"

namespace hapticd::scene {

std::string summarize(const SceneSpec& s) {
  std::ostringstream o;
  o << "scene '" << s.name << "' (" << s.file << "): valid, " << kSceneFormat << "\n";
  if (!s.description.empty()) o << "  " << s.description << "\n";

  std::array<int, contact::kShapeNames.size()> by_type{};
  size_t triangles = 0, no_collider = 0, dynamic = 0, kinematic = 0;
  for (const Entity& e : s.entities) {
    if (e.collider) {
      ++by_type[static_cast<size_t>(e.collider->type)];
      triangles += e.collider->mesh.triangles.size();
    } else {
      ++no_collider;
    }
    dynamic += e.body.type == BodyType::kDynamic;
    kinematic += e.body.type == BodyType::kKinematic;
  }
  o << "  entities:  " << s.entities.size();
  const char* sep = " (";
  for (size_t i = 0; i < by_type.size(); ++i) {
    if (by_type[i] == 0) continue;
    o << sep << by_type[i] << ' ' << contact::kShapeNames[i];
    sep = ", ";
  }
  if (no_collider) o << sep << no_collider << " without collider", sep = ", ";
  if (sep[0] == ',') o << ')';
  o << "; " << dynamic << " dynamic, " << kinematic << " kinematic\n";
  if (triangles) o << "  meshes:    " << triangles << " triangles\n";
  o << "  materials: " << s.materials.size();
  sep = " (";
  for (const auto& [name, m] : s.materials) {
    o << sep << name << ": " << m.stiffness_N_m << " N/m";
    sep = ", ";
  }
  if (!s.materials.empty()) o << ')';
  o << "\n";
  for (int hi = 0; hi < s.hand_count(); ++hi) {
    const SceneSpec one = one_hand(s, hi);  // each hand's sections (two hands: hands:)
    const HandSpec& h = one.hand;
    o << "  hand:      " << (h.side == HandSide::kRight ? "right" : "left") << ", length " << h.hand_length_m * 1000.0
      << " mm, breadth " << h.hand_breadth_m * 1000.0 << " mm, sensor layout "
      << hand::kLayoutNames[static_cast<size_t>(h.sensor_layout)];
    if (!h.calibration_file.empty()) o << ", calibration " << h.calibration_file;
    o << "\n";
    o << "  glove:     " << one.glove.driver.text;
    if (!one.glove.options.entries.empty()) o << " (" << one.glove.options.entries.size() << " options)";
    o << "; filter " << one.filter.name << "\n";
    o << "  devices:   " << one.devices.size();
    sep = " (";
    for (const DeviceSpec& d : one.devices) {
      o << sep << kFingerNames[static_cast<size_t>(d.finger)] << ": " << d.driver.text << ", max " << d.max_force_N
        << " N";
      sep = "; ";
    }
    if (!one.devices.empty()) o << ')';
    o << "\n";
  }
  o << "  loop:      " << s.loop.rate_hz << " Hz, " << kClockNames[static_cast<size_t>(s.loop.clock)] << ", ";
  if (s.loop.duration_s > 0)
    o << s.loop.duration_s << " s";
  else
    o << "until stopped";
  o << ", seed " << s.loop.seed << "\n";
  o << "  outputs:   record " << (s.outputs.record_dir.empty() ? "off" : s.outputs.record_dir) << ", plots "
    << (s.outputs.plots ? "on" : "off") << ", dds "
    << (s.outputs.dds.enabled ? "on (domain " + std::to_string(s.outputs.dds.domain_id) + ")" : std::string("off"))
    << "\n";
  if (s.script && !s.script->empty()) {
    o << "  script:   ";
    for (size_t f = 0; f < kNumFingers; ++f)
      if (s.script->fingers[f])
        o << ' ' << kFingerNames[f] << " (" << kScriptMotionNames[static_cast<size_t>(s.script->fingers[f]->motion)]
          << ")";
    o << "\n";
  }
  return o.str();
}

}  // namespace hapticd::scene
