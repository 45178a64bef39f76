// Proxy (god-object) haptic rendering for fingertips, and the force law.
//
// One sphere proxy per fingertip stays outside every collider and follows the tracked fingertip
// (Zilles & Salisbury 1995; Ruspini et al. 1997): each tick the proxy moves toward the tracked
// centre inside the intersection of half-spaces {y : n_i·(y − p_i) ≥ r} built from every convex piece
// (primitive, or mesh triangle) within reach of the proxy; the move is clipped to that reach, so the
// straight path stays in a convex region free of all colliders: no pop-through of thin objects at any
// speed, and the proxy stays on the surface it first touched however deep the finger sinks. Then
// Coulomb friction (static/dynamic cone with stick/slip state), the material's spring and damper on
// the proxy–fingertip offset, an onset ramp against chatter, and a smooth saturation knee.
//
// Stages are functions of (const RenderModel&, RenderData&): nothing allocates per tick.
#pragma once

#include <array>
#include <memory>
#include <span>
#include <vector>

#include "engine/contact/contact_world.h"
#include "engine/core/finger.h"
#include "engine/core/math.h"
#include "engine/render/contact_events.h"

namespace hapticd::render {

// What a fingertip feels on a surface. Defaults match engine/scene's.
struct Material {
  double stiffness_N_m = 500.0;   // spring on the proxy–fingertip offset
  double damping_Ns_m = 0.0;      // on the normal approach speed (never pulls)
  double static_friction = 0.0;   // Coulomb: stick while |f_t| ≤ μ_s f_n ...
  double dynamic_friction = 0.0;  // ... and slide holding |f_t| = μ_d f_n (μ_d ≤ μ_s)
};

struct RenderParams {
  double tip_radius_m = 0.008;        // fingertip (and proxy) sphere radius
  double max_force_N = 1.5;           // device rating: |f| never exceeds it
  double knee_fraction = 0.8;         // linear up to knee·max_force, then a smooth (C¹) approach to max
  double onset_rise_s = 0.005;        // force ramps in (smoothstep) over this after a contact onset
  int release_ticks = 5;              // a contact must be lost this many ticks to count as released
  double max_step_m = 0.01;           // proxy travel per iteration (bounds the query reach)
  int iterations = 3;                 // proxy motion iterations per tick (re-linearise curved surfaces)
  double contact_tol_m = 1e-6;        // a constraint this close to the proxy is an active contact
  double velocity_cutoff_hz = 100.0;  // low-pass of the fingertip velocity (damping)
  bool report_tip_contacts = true;    // also query the tracked sphere itself (depth per collider)
};

inline constexpr int kMaxConstraints = 48;  // convex pieces near one proxy (mesh triangles)
inline constexpr int kMaxTipContacts = 8;   // colliders reported for the tracked sphere

struct FingerInput {
  bool active = false;  // a fingertip this run renders (tracked or scripted)
  bool valid = false;   // this tick's pose is good (false: tracking loss -> force zero)
  Vec3 p_W_tip = Vec3::Zero();
  Quat q_W_tip = Quat::Identity();  // orientation of the segment G carrying the device (G in W)
};

struct FingerOutput {
  bool contact = false;     // the proxy touches something (after the release hysteresis)
  bool slipping = false;    // friction: sliding (true) or sticking
  bool saturated = false;   // the knee clipped the force
  int collider = -1;        // main touched collider (largest share of the force), -1 none
  int num_constraints = 0;  // active proxy constraints (1 face, 2 edge/crease, 3 corner)
  double depth_m = 0.0;     // how far the fingertip is beyond the proxy along the normal
  Vec3 n_W = Vec3::Zero();  // contact normal (unit, from surface toward the finger) or zero
  Vec3 p_W_proxy = Vec3::Zero();
  Vec3 p_W_contact = Vec3::Zero();  // surface point under the proxy
  Vec3 f_W = Vec3::Zero();          // force on the finger, world frame (N)
  Vec3 f_G = Vec3::Zero();          // same, in the frame G of the segment carrying the device (q_W_tip)
  int num_tip_contacts = 0;         // the tracked sphere's own contacts (penetration per collider)
  std::array<contact::Contact, kMaxTipContacts> tip_contacts{};
};

struct FingerState {
  bool initialised = false;
  bool sticking = true;
  bool touching = false;  // contact state with hysteresis
  int lost_ticks = 0;
  double onset_elapsed_s = 0.0;
  int anchor_collider = -1;  // proxy carried along by this collider's motion
  Vec3 anchor_C = Vec3::Zero();
  Vec3 p_W_proxy = Vec3::Zero();
  Vec3 p_W_tip_prev = Vec3::Zero();
  Vec3 v_W_tip = Vec3::Zero();                                  // filtered
  std::array<contact::Contact, kMaxConstraints> constraints{};  // scratch
};

struct RenderModel {
  RenderParams params;
  std::vector<Material> materials;  // indexed by ColliderDesc::material; at least one
  double dt_s = 0.001;
  // per-finger device rating (N); <= 0 uses params.max_force_N
  std::array<double, kNumFingers> max_force_N{0, 0, 0, 0, 0};
};

struct RenderData {
  // the scene's world; with two hands both hands' RenderData share one (loop::make_data)
  std::shared_ptr<contact::ContactWorld> world;
  std::array<FingerInput, kNumFingers> in{};
  std::array<FingerState, kNumFingers> state{};
  std::array<FingerOutput, kNumFingers> out{};
  ContactEventState event_state{};
  ContactEvents events{};  // this tick's contact and grasp events (contact_events.h), after `out`
};

// Builds the data for a model: the contact world from the colliders (throws InputError), or, given
// `shared_world` (a second hand in the same scene), that world.
RenderData make_render_data(const RenderModel& model, std::span<const contact::ColliderDesc> colliders,
                            const contact::WorldParams& world_params,
                            std::shared_ptr<contact::ContactWorld> shared_world = nullptr);

// One tick: every active finger's proxy, contact and force (in[] -> out[]); no dynamics step.
void render_fingers(const RenderModel& model, RenderData& data);
// Applies each finger's reaction (−f_W) to the dynamic bodies it touches (call after render_fingers).
void apply_reactions(RenderData& data);
// apply_reactions, then one dynamics step of dt.
void apply_reactions_and_step(const RenderModel& model, RenderData& data);

// The force law's pieces (public for tests).
Vec3 saturate(const Vec3& f, const RenderParams& p, bool* saturated = nullptr);
Vec3 saturate(const Vec3& f, double max_force_N, double knee_fraction, bool* saturated = nullptr);
double onset_gain(double elapsed_s, double rise_s);  // smoothstep 0 -> 1

}  // namespace hapticd::render
