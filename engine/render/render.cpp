// Fingertip proxies: constrained motion, friction, force law, reactions on dynamic bodies.
#include "engine/render/render.h"

#include <algorithm>
#include <cmath>

#include "engine/core/error.h"

namespace hapticd::render {

using contact::Contact;
using contact::ContactWorld;
using contact::Motion;
using contact::QueryMode;

namespace {

constexpr double kParallel = 1.0 - 1e-9;
constexpr double kFirstReach_m =
    0.5e-3;  // first look-ahead of the proxy per iteration  // two constraint normals this aligned are the same plane

// Half-space a·y >= b of the proxy centre y, from a contact (p on the surface, n outward) and radius r.
double plane_b(const Contact& c, double r) { return c.n_W.dot(c.p_W) + r; }

// Minimum-norm correction of h onto the planes in `act` (equalities). false if degenerate.
bool solve_active(const Vec3& h, const Contact* cs, const int* act, int na, double r, Vec3& y, double* lambda) {
  if (na == 1) {
    const Contact& c = cs[act[0]];
    lambda[0] = plane_b(c, r) - c.n_W.dot(h);
    y = h + lambda[0] * c.n_W;
    return true;
  }
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (int i = 0; i < na; ++i) {
    A.row(i) = cs[act[i]].n_W.transpose();
    rhs(i) = plane_b(cs[act[i]], r) - cs[act[i]].n_W.dot(h);
  }
  if (na == 2) {
    Eigen::Matrix2d M = A.topRows<2>() * A.topRows<2>().transpose();
    const double det = M.determinant();
    if (std::abs(det) < 1e-12) return false;
    const Eigen::Vector2d l = M.inverse() * rhs.head<2>();
    lambda[0] = l(0);
    lambda[1] = l(1);
    y = h + A.topRows<2>().transpose() * l;
    return true;
  }
  const Eigen::Matrix3d M = A * A.transpose();
  if (std::abs(M.determinant()) < 1e-12) return false;
  const Eigen::Vector3d l = M.inverse() * rhs;
  for (int i = 0; i < 3; ++i) lambda[i] = l(i);
  y = h + A.transpose() * l;
  return true;
}

// Projects h onto the intersection of the half-spaces of cs[0..n) (Zilles–Salisbury active set,
// at most 3 planes: a face, an edge or a corner). false if it did not settle (caller stays put).
bool project(const Vec3& h, const Contact* cs, int n, double r, Vec3& g) {
  int act[3];
  int na = 0;
  g = h;
  for (int iter = 0; iter < 12; ++iter) {
    int worst = -1;
    double worst_v = -1e-12;
    for (int i = 0; i < n; ++i) {
      const double v = cs[i].n_W.dot(g) - plane_b(cs[i], r);
      if (v < worst_v) {
        worst_v = v;
        worst = i;
      }
    }
    if (worst < 0) return true;
    // the same plane as an active one (tessellated faces): swap it in, it is the more restrictive
    int slot = -1;
    for (int j = 0; j < na; ++j)
      if (cs[act[j]].n_W.dot(cs[worst].n_W) > kParallel) slot = j;
    if (slot >= 0) {
      act[slot] = worst;
    } else if (na < 3) {
      act[na++] = worst;
    } else {
      return false;  // would need a 4th plane (apex of 4+ faces): caller keeps the proxy where it is
    }
    double lambda[3];
    Vec3 y;
    while (true) {
      if (!solve_active(h, cs, act, na, r, y, lambda)) {
        // dependent planes (e.g. three through one line): keep the newest and the most violated other
        if (na <= 1) return false;
        act[0] = act[na - 1];
        na = 1;
        continue;
      }
      // drop planes that would pull (negative multiplier): they are not needed
      int neg = -1;
      for (int j = 0; j < na; ++j)
        if (lambda[j] < 0 && (neg < 0 || lambda[j] < lambda[neg])) neg = j;
      if (neg < 0 || na == 1) break;
      for (int j = neg; j + 1 < na; ++j) act[j] = act[j + 1];
      --na;
    }
    g = y;
  }
  return false;
}

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

void render_finger(const RenderModel& model, int finger, const ContactWorld& world, const FingerInput& in,
                   FingerState& st, FingerOutput& out) {
  const RenderParams& P = model.params;
  const double r = P.tip_radius_m;
  const double dt = model.dt_s;
  out.contact = false;
  out.slipping = false;
  out.saturated = false;
  out.collider = -1;
  out.num_constraints = 0;
  out.depth_m = 0.0;
  out.n_W.setZero();
  out.p_W_contact.setZero();
  out.f_W.setZero();
  out.f_G.setZero();
  out.num_tip_contacts = 0;
  if (!in.active) return;
  if (!in.valid || !all_finite(in.p_W_tip)) {
    // tracking loss: no force; the proxy waits where it is
    st.touching = false;
    st.lost_ticks = 0;
    out.p_W_proxy = st.p_W_proxy;
    return;
  }
  const Vec3 h = in.p_W_tip;
  if (!st.initialised) {
    st = FingerState{};
    st.initialised = true;
    st.p_W_proxy = h;
    st.p_W_tip_prev = h;
  }
  // fingertip velocity (for damping): first-order low-pass of the finite difference
  const double a = 1.0 - std::exp(-2.0 * kPi * P.velocity_cutoff_hz * dt);
  st.v_W_tip += a * ((h - st.p_W_tip_prev) / dt - st.v_W_tip);
  st.p_W_tip_prev = h;

  // the proxy rides along with the moving body it touched
  Vec3 x0 = st.p_W_proxy;
  if (st.anchor_collider >= 0) x0 = world.pose(st.anchor_collider) * st.anchor_C;

  // frictionless goal: constrained motion toward h, each step inside the convex free region
  Contact* cs = st.constraints.data();
  Vec3 x = x0;
  for (int it = 0; it < P.iterations; ++it) {
    const double L = std::min((h - x).norm(), P.max_step_m);
    if (L < 1e-12) break;
    // Query a short reach first (a pressed or sliding proxy barely moves; a deep finger makes |h − x|
    // large but not the step), widen only when the proposed step needs it. Every move stays within
    // the reach whose pieces were all constrained, so it is collision-free whatever the reach.
    double reach = std::min(L, kFirstReach_m);
    bool moved = false;
    for (int widen = 0; widen < 4; ++widen) {
      const int n = world.query_sphere(x, r, reach + P.contact_tol_m, QueryMode::kPerFeature, st.constraints);
      double safe = reach;
      if (n == kMaxConstraints) {
        // possibly truncated to the nearest: whatever was dropped is farther than every kept piece
        double far = 0.0;
        for (int i = 0; i < n; ++i) far = std::max(far, cs[i].distance_m);
        safe = std::min(safe, std::max(far, 0.0));
      }
      Vec3 g;
      if (!project(h, cs, n, r, g)) break;
      Vec3 d = g - x;
      const double dn = d.norm();
      if (dn > safe && reach < L && safe == reach) {
        reach = std::min(L, std::max(dn, 4.0 * reach));  // the step wants more room: look farther
        continue;
      }
      if (dn > safe) d *= safe / dn;
      x += d;
      moved = d.norm() >= 1e-9;
      break;
    }
    if (!moved) break;
  }
  const Vec3 g_star = x;

  // active contacts at the goal (tolerance covers the re-linearisation gap on curved surfaces)
  const double active_tol = std::max(P.contact_tol_m, 5e-5);
  int n = world.query_sphere(g_star, r, active_tol, QueryMode::kPerFeature, st.constraints);
  const Vec3 off = g_star - h;
  const double dn = off.norm();
  const bool touching_now = n > 0 && dn > 1e-9;

  Vec3 proxy = g_star;
  if (touching_now) {
    const Vec3 nh = off / dn;
    // material: mean over the touched colliders (each collider once)
    Material m{0, 0, 0, 0};
    int count = 0;
    for (int i = 0; i < n; ++i) {
      bool seen = false;
      for (int j = 0; j < i; ++j) seen = seen || cs[j].collider == cs[i].collider;
      if (seen) continue;
      const int mi = std::clamp(world.material(cs[i].collider), 0, static_cast<int>(model.materials.size()) - 1);
      const Material& mm = model.materials[static_cast<size_t>(mi)];
      m.stiffness_N_m += mm.stiffness_N_m;
      m.damping_Ns_m += mm.damping_Ns_m;
      m.static_friction += mm.static_friction;
      m.dynamic_friction += mm.dynamic_friction;
      ++count;
    }
    m.stiffness_N_m /= count;
    m.damping_Ns_m /= count;
    m.static_friction /= count;
    m.dynamic_friction = std::min(m.dynamic_friction / count, m.static_friction);

    // friction cone: the proxy sticks at x0 while the tangential offset is inside μ_s·(normal offset);
    // once sliding, it trails the frictionless goal at μ_d·(normal offset)
    // (x0 is taken onto the contact surface first: only its tangential offset counts)
    const Vec3 e = x0 - g_star;
    const Vec3 et = e - e.dot(nh) * nh;
    const double etn = et.norm();
    if (st.sticking && etn <= m.static_friction * dn) {
      proxy = g_star + et;
    } else if (etn <= m.dynamic_friction * dn * (1.0 + 1e-9) + 1e-12) {  // at rest on the cone: sticks
      proxy = g_star + et;
      st.sticking = true;
    } else {
      proxy = g_star + et * (m.dynamic_friction * dn / etn);
      st.sticking = false;
    }
    // at creases and corners the tangential point may cut a neighbouring plane: project it back
    if (etn > 0) {
      Vec3 q;
      if (project(proxy, cs, n, r, q))
        proxy = q;
      else
        proxy = g_star;
    }
    // reaction split and main collider: weight by how much each normal carries the force
    const Vec3 fdir = (proxy - h).normalized();
    double best_w = -1.0;
    for (int i = 0; i < n; ++i) {
      const double w = std::max(0.0, cs[i].n_W.dot(fdir));
      if (w > best_w) {
        best_w = w;
        out.collider = cs[i].collider;
        out.p_W_contact = cs[i].p_W;
      }
    }
    // spring on the offset, damper on the normal approach speed (relative to the surface)
    const Vec3 v_rel = st.v_W_tip - world.velocity_at(out.collider, out.p_W_contact);
    Vec3 f = m.stiffness_N_m * (proxy - h) - m.damping_Ns_m * v_rel.dot(nh) * nh;
    const double fn = f.dot(nh);
    if (fn < 0) f -= fn * nh;  // a surface pushes, never pulls
    out.n_W = nh;
    out.depth_m = std::max(0.0, (proxy - h).dot(nh));
    out.slipping = !st.sticking;
    out.num_constraints = n;
    out.f_W = f;
  } else {
    st.sticking = true;
    n = 0;
  }

  // contact hysteresis and onset ramp
  if (touching_now) {
    if (!st.touching) {
      st.touching = true;
      st.onset_elapsed_s = 0.0;
    }
    st.lost_ticks = 0;
  } else if (st.touching && ++st.lost_ticks >= P.release_ticks) {
    st.touching = false;
  }
  out.contact = st.touching;
  if (st.touching) {
    out.f_W *= onset_gain(st.onset_elapsed_s, P.onset_rise_s);
    st.onset_elapsed_s += dt;
  }
  const double f_max = model.max_force_N[static_cast<size_t>(finger)] > 0
                           ? model.max_force_N[static_cast<size_t>(finger)]
                           : P.max_force_N;
  out.f_W = saturate(out.f_W, f_max, P.knee_fraction, &out.saturated);
  out.f_G = in.q_W_tip.conjugate() * out.f_W;

  // keep the proxy; anchor it to a moving body it rests on
  st.p_W_proxy = proxy;
  out.p_W_proxy = proxy;
  st.anchor_collider = -1;
  if (touching_now && out.collider >= 0 && world.motion(out.collider) != Motion::kStatic) {
    st.anchor_collider = out.collider;
    st.anchor_C = world.pose(out.collider).inverse() * proxy;
  }
  // the tracked sphere's own penetration per collider
  if (P.report_tip_contacts) {
    out.num_tip_contacts = world.query_sphere(h, r, 0.0, QueryMode::kPerCollider, out.tip_contacts);
  }
}

}  // namespace

Vec3 saturate(const Vec3& f, const RenderParams& p, bool* saturated) {
  return saturate(f, p.max_force_N, p.knee_fraction, saturated);
}

Vec3 saturate(const Vec3& f, double max_force_N, double knee_fraction, bool* saturated) {
  const double mag = f.norm();
  const double fk = knee_fraction * max_force_N;
  const double span = max_force_N - fk;
  if (saturated) *saturated = mag > fk;
  if (mag <= fk) return f;
  if (span <= 0) return f * (max_force_N * (1.0 - 1e-12) / mag);
  // C¹ at the knee (slope 1), asymptotic to the maximum, never above it
  const double out = fk + span * std::tanh((mag - fk) / span);
  return f * (std::min(out, max_force_N * (1.0 - 1e-12)) / mag);  // rounding never lands above
}

double onset_gain(double elapsed_s, double rise_s) {
  if (rise_s <= 0) return 1.0;
  return smoothstep(elapsed_s / rise_s);
}

RenderData make_render_data(const RenderModel& model, std::span<const contact::ColliderDesc> colliders,
                            const contact::WorldParams& world_params,
                            std::shared_ptr<contact::ContactWorld> shared_world) {
  if (model.materials.empty() && !colliders.empty()) throw InputError("render: at least one material is needed");
  for (const auto& c : colliders)
    if (c.material < 0 || c.material >= static_cast<int>(model.materials.size()))
      throw InputError("collider '" + c.name + "': material index out of range");
  RenderData d;
  d.world = shared_world ? std::move(shared_world) : std::make_shared<ContactWorld>(colliders, world_params);
  return d;
}

void render_fingers(const RenderModel& model, RenderData& data) {
  for (int f = 0; f < kNumFingers; ++f) {
    const auto i = static_cast<size_t>(f);
    render_finger(model, f, *data.world, data.in[i], data.state[i], data.out[i]);
  }
  detect_contact_events(data.out, *data.world, data.event_state, data.events);
}

void apply_reactions_and_step(const RenderModel& model, RenderData& data) {
  if (!data.world->has_moving_bodies()) return;
  apply_reactions(data);
  data.world->step(model.dt_s);
}

void apply_reactions(RenderData& data) {
  ContactWorld& world = *data.world;
  if (!world.has_moving_bodies()) return;
  for (int f = 0; f < kNumFingers; ++f) {
    const auto i = static_cast<size_t>(f);
    const FingerOutput& o = data.out[i];
    const int n = o.num_constraints;
    if (n == 0 || o.f_W.squaredNorm() == 0.0) continue;
    const Contact* cs = data.state[i].constraints.data();
    const Vec3 fdir = o.f_W.normalized();
    double wsum = 0.0;
    for (int k = 0; k < n; ++k) wsum += std::max(0.0, cs[k].n_W.dot(fdir));
    if (wsum <= 0) continue;
    // equal and opposite: the finger's force, reversed, shared over the touched pieces
    for (int k = 0; k < n; ++k) {
      const double w = std::max(0.0, cs[k].n_W.dot(fdir)) / wsum;
      if (w > 0) world.apply_force(cs[k].collider, -w * o.f_W, cs[k].p_W);
    }
  }
}

}  // namespace hapticd::render
