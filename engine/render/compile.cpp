#include "engine/render/compile.h"

#include "engine/core/error.h"

namespace hapticd::render {

Compiled compile(const scene::SceneSpec& spec, double dt_s) {
  Compiled c;
  c.model.dt_s = dt_s;
  c.world.spawn_slots = spec.loop.spawn_slots;
  for (const scene::Entity& e : spec.entities) {
    c.collider_of_entity.push_back(e.collider ? static_cast<int>(c.colliders.size()) : -1);
    if (!e.collider) {
      c.frames.emplace_back(e.name, e.X_WE.pose());
      continue;
    }
    const scene::Collider& k = *e.collider;
    contact::ColliderDesc d;
    d.name = e.name;
    d.shape = k.type;  // the scene reads engine/contact's shape declarations
    d.half_extents_m = k.half_extents_m;
    d.radius_m = k.radius_m;
    d.height_m = k.height_m;
    d.normal = k.normal;
    d.offset_m = k.offset_m;
    d.mesh = k.mesh;
    d.X_WC = e.X_WE.pose();
    d.motion = e.body.type;
    d.mass_kg = e.body.mass_kg;
    d.material = static_cast<int>(c.model.materials.size());
    Material m;
    m.stiffness_N_m = e.material.stiffness_N_m;
    m.damping_Ns_m = e.material.damping_Ns_m;
    m.static_friction = e.material.static_friction;
    m.dynamic_friction = e.material.dynamic_friction;
    c.model.materials.push_back(m);
    c.material_names.push_back(e.material.name);
    c.colliders.push_back(std::move(d));
  }
  c.first_named_material = static_cast<int>(c.model.materials.size());
  for (const auto& [name, sm] : spec.materials) {
    c.model.materials.push_back(Material{sm.stiffness_N_m, sm.damping_Ns_m, sm.static_friction, sm.dynamic_friction});
    c.material_names.push_back(name);
  }
  if (c.model.materials.empty()) {
    c.model.materials.push_back(Material{});
    c.material_names.emplace_back();
  }
  bool any = false;
  for (const scene::DeviceSpec& dev : spec.devices) {
    const auto f = static_cast<size_t>(dev.finger);
    c.active[f] = true;
    c.model.max_force_N[f] = dev.max_force_N;
    any = true;
  }
  if (spec.script) {
    for (int f = 0; f < kNumFingers; ++f) {
      const auto i = static_cast<size_t>(f);
      if (!spec.script->fingers[i]) continue;
      c.script[i] = spec.script->fingers[i];
      c.active[i] = true;
      c.scripted = true;
      any = true;
    }
  }
  if (!any) c.active.fill(true);
  return c;
}

int named_material(const Compiled& c, std::string_view name) {
  for (size_t i = static_cast<size_t>(c.first_named_material); i < c.material_names.size(); ++i)
    if (c.material_names[i] == name) return static_cast<int>(i);
  return -1;
}

void apply_script(const Compiled& c, double t_s, RenderData& data) {
  for (int f = 0; f < kNumFingers; ++f) {
    const auto i = static_cast<size_t>(f);
    if (!c.script[i]) continue;
    FingerInput& in = data.in[i];
    in.active = true;
    in.valid = true;
    in.p_W_tip = scene::script_position(*c.script[i], t_s);
    in.q_W_tip = Quat::Identity();
  }
}

}  // namespace hapticd::render
