// Scene → Model. Each stage owner compiles its Model part here, from its section of the SceneSpec,
// between the loop part and the column registry (which may depend on every part).
#include <fstream>
#include <sstream>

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
  // m.fusion = fusion::compile(spec.filter, spec.hand, m.dt_s);
  // m.hand = hand::compile(spec.hand);
  // m.contact = contact::compile(spec.entities);
  // m.render = render::compile(spec.entities, spec.devices);
  // m.device = device::compile(spec.devices, m.dt_s);

  m.columns = build_columns(m);
  return m;
}

}  // namespace hapticd::loop
