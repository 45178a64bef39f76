#include "engine/loop/step.h"

namespace hapticd::loop {

namespace {
const Pipeline& default_pipeline_instance() {
  static const Pipeline p = default_pipeline();
  return p;
}
}  // namespace

void step_sense(const Pipeline& p, const Model& m, Data& d) noexcept {
  for (const Stage& s : p.sense) s.fn(m, d);
}

void step_act(const Pipeline& p, const Model& m, Data& d) noexcept {
  for (const Stage& s : p.act) s.fn(m, d);
}

void step_sense(const Model& m, Data& d) noexcept { step_sense(default_pipeline_instance(), m, d); }
void step_act(const Model& m, Data& d) noexcept { step_act(default_pipeline_instance(), m, d); }

}  // namespace hapticd::loop
