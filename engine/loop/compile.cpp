// Scene → Model. Each stage owner compiles its Model part here, from its section of the SceneSpec,
// between the loop part and the column registry (which may depend on every part).
#include <fstream>
#include <sstream>

#include "engine/core/error.h"
#include "engine/fusion/factory.h"
#include "engine/loop/compile_device.h"
#include "engine/loop/model.h"
#include "engine/scene/spec.h"

namespace hapticd::loop {

namespace {
std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int layout_sensor_count(scene::SensorLayout l) {
  switch (l) {
    case scene::SensorLayout::kPaper12: return 12;
    case scene::SensorLayout::kDevices11: return 11;
    case scene::SensorLayout::kPrototype6: return 6;
    case scene::SensorLayout::kPrototype5: return 5;
  }
  return 0;
}

// One filter for every sensor of the layout, parameters from the scene's `filter:` section; a bad key
// or value is reported at its place in the scene file.
fusion::FusionModel compile_fusion(const scene::SceneSpec& spec, double dt_s) {
  const std::string name = scene::kFilterNames[static_cast<std::size_t>(spec.filter.kind)];
  fusion::ParamMap params;
  for (const auto& [key, p] : spec.filter.params.entries) {
    try {
      fusion::make_filter(name, {{key, p.value}}, dt_s);
    } catch (const InputError& e) {
      throw InputError(p.where, e.what());
    }
    params[key] = p.value;
  }
  return fusion::make_fusion_model(layout_sensor_count(spec.hand.sensor_layout), name, params, dt_s);
}
}  // namespace

Model compile(const scene::SceneSpec& spec, const CompileOptions& options) {
  Model m;
  LoopParams lp;
  lp.rate_hz = spec.loop.rate_hz;
  lp.clock = spec.loop.clock == scene::ClockKind::kOffline ? ClockKind::kOffline : ClockKind::kRealtime;
  lp.duration_s = spec.loop.duration_s;
  lp.seed = spec.loop.seed;
  compile_loop_part(m, lp, options);
  m.scene_path = spec.file;
  m.scene_text = spec.file.empty() ? std::string() : read_text(spec.file);

  // ---- module parts, in pipeline order (owners add theirs):
  m.fusion = compile_fusion(spec, m.dt_s);
  // m.hand = hand::compile(spec.hand);
  // m.contact = contact::compile(spec.entities);
  // m.render = render::compile(spec.entities, spec.devices);
  m.device = compile_devices(spec.devices, m.loop.rate_hz);

  m.columns = build_columns(m);
  return m;
}

}  // namespace hapticd::loop
