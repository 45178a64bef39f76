// SceneSpec: a scene file, parsed and validated, as plain structs. SI units everywhere (m, kg, s, rad,
// N, N/m, N·s/m, Hz, µT); degrees in the file are converted to radians by the parser. Every part keeps
// the SourceLocation (file:line:column) it came from, so later stages (Model compile, drivers, filters)
// can still name the offending place in the file. The format is documented in engine/scene/README.md.
//
// This header has no third-party dependency besides Eigen: yaml-cpp stays inside engine/scene.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "engine/contact/shape.h"
#include "engine/core/error.h"
#include "engine/core/finger.h"
#include "engine/core/math.h"
#include "engine/core/sensor_units.h"
#include "engine/hand/layouts.h"

namespace hapticd::scene {

inline constexpr const char* kSceneFormat = "hapticd-scene/1";

// ---------------------------------------------------------------------------------------------------
// Late-validated maps. Sections whose keys belong to another module (filter params, device geometry
// overrides, driver options) are kept as maps whose entries remember where they came from. The owning
// module validates them with check_keys()/the typed getters below, and its errors still name the file.

struct Param {
  double value = 0.0;
  SourceLocation where;  // of the value
};

// KEY: number. E.g. filter params, device geometry overrides, DDS per-topic rates.
struct ParamMap {
  std::map<std::string, Param> entries;
  SourceLocation where;  // of the map itself (or of its parent key when absent)

  bool has(const std::string& key) const { return entries.count(key) != 0; }
  double get(const std::string& key, double default_value) const;
  // Throws InputError at the first key not in `allowed`, with a "did you mean" suggestion.
  void check_keys(const std::vector<std::string>& allowed, const std::string& section) const;
};

// Driver options: a typed map. Each driver declares its keys (driver_options.h, collected by
// drivers::catalog()); the parser checks names, types and ranges against that declaration, so the
// values here are valid (given ParseOptions::drivers; without it they are typed by their look).
using OptionValue = std::variant<bool, int64_t, double, std::string, std::vector<double>>;
struct Option {
  OptionValue value;
  SourceLocation where;
};
struct OptionMap {
  std::map<std::string, Option> entries;
  SourceLocation where;

  bool has(const std::string& key) const { return entries.count(key) != 0; }
  // Typed reads with defaults. An integer option also reads as a number. Throws InputError if the
  // stored type differs (cannot happen for declared keys).
  double number(const std::string& key, double default_value) const;
  int64_t integer(const std::string& key, int64_t default_value) const;
  bool boolean(const std::string& key, bool default_value) const;
  std::string string(const std::string& key, const std::string& default_value) const;
  std::vector<double> numbers(const std::string& key, const std::vector<double>& default_value) const;
  // Every option as text (numbers in shortest round-trip form, lists as "x,y,z", bools as true/false),
  // for drivers that take a string map.
  std::map<std::string, std::string> as_strings() const;
};

// A driver given as "kind" or "kind:argument", e.g. "sim", "serial:/dev/ttyUSB0@57600", "replay:log.bin".
struct DriverSpec {
  std::string text;      // as written
  std::string kind;      // "sim", "serial", "replay", "none"
  std::string argument;  // after the first ':' (empty if none); replay paths are resolved against the scene dir
  SourceLocation where;
};

// ---------------------------------------------------------------------------------------------------
// Entities

// Pose of a frame in the world (or in its parent): X = [R(q) | p].
struct Transform {
  Vec3 p_m = Vec3::Zero();
  Quat q = Quat::Identity();  // unit quaternion; files give w,x,y,z or rpy_deg (roll-pitch-yaw, extrinsic XYZ)

  Pose pose() const {
    Pose X = Pose::Identity();
    X.linear() = q.toRotationMatrix();
    X.translation() = p_m;
    return X;
  }
};

// Shapes and motions are engine/contact's (shape.h: names, the keys each shape takes, which may be
// dynamic); the scene uses them under its own names.
using TriangleMesh = contact::TriangleMesh;  // in the entity frame, scale applied
using ColliderType = contact::ShapeType;
using BodyType = contact::Motion;

// Shapes are centred on the entity frame; capsules and cylinders have their axis along entity z.
struct Collider {
  ColliderType type = ColliderType::kBox;
  Vec3 half_extents_m = Vec3::Zero();  // box
  double radius_m = 0.0;               // sphere, capsule, cylinder
  double height_m = 0.0;               // cylinder: full height; capsule: distance between the hemisphere centres
  Vec3 normal = Vec3::UnitZ();  // plane: unit normal (entity frame); points of the plane satisfy normal·x = offset
  double offset_m = 0.0;        // plane
  std::string mesh_file;        // mesh: path as resolved (relative to the scene file's directory)
  double mesh_scale = 1.0;      // mesh: file units → m (e.g. 0.001 for a file in mm)
  TriangleMesh mesh;            // mesh: loaded at parse time
  SourceLocation where;
};

struct RigidBody {
  BodyType type = BodyType::kStatic;
  double mass_kg = 0.0;  // > 0 for dynamic bodies; 0 otherwise
  SourceLocation where;
};

// Haptic material: what the fingertip feels when it touches the surface.
struct Material {
  std::string name;              // name in `materials:`, or empty for an inline material
  double stiffness_N_m = 500.0;  // normal stiffness (≈0.5 N/mm, a soft fingertip-scale contact)
  double damping_Ns_m = 0.0;     // normal damping
  double static_friction = 0.0;  // Coulomb coefficients, dynamic ≤ static
  double dynamic_friction = 0.0;
  SourceLocation where;
};

struct Entity {
  std::string name;  // unique in the scene
  Transform X_WE;    // pose of the entity frame E in the world W
  std::optional<Collider> collider;
  RigidBody body;     // static when the file has no rigid_body
  Material material;  // the scene's default material when the file has none
  SourceLocation where;
};

// ---------------------------------------------------------------------------------------------------
// Hand, glove, filter, devices

// Sensor layouts are engine/hand's (layouts.h: ids, names, sensor counts).
using SensorLayout = hand::LayoutId;

// hand.tracker: a VR tracker strapped to the hand sends the wrist pose commands (engine/hand/tracker_fusion.h).
struct TrackerSpec {
  bool enabled = false;      // the section is present
  Transform X_TP;            // `offset`: the palm frame P in the tracker's frame T
  double latency_s = 0.020;  // age of a tracker pose when it reaches the server
  double tau_s = 0.25;       // time constant of the palm heading correction
  double timeout_s = 0.5;    // no pose for this long: correction and position held
  SourceLocation where;
};

struct HandSpec {
  HandSide side = HandSide::kRight;
  double hand_length_m = 0.190;  // distal wrist crease to middle fingertip
  double hand_breadth_m = 0.085;
  // Explicit kinematic segment lengths, proximal to distal; empty = scaled from hand length/breadth.
  // Thumb: 3 (metacarpal, proximal, distal); other fingers: 4 (metacarpal, proximal, middle, distal).
  std::array<std::vector<double>, kNumFingers> link_lengths_m;
  SensorLayout sensor_layout = SensorLayout::kPaper12;
  Transform X_WA;                // wrist anchor pose in the world (until a VR tracker sends one)
  std::string calibration_file;  // optional, resolved against the scene dir; empty = none
  // Joint-constraint heading correction time constant (engine/hand/heading_constraint.h); unset = 1 s
  // for layouts that carry fingertip devices (devices-11, prototype-5), off otherwise; 0 = off.
  std::optional<double> joint_heading_tau_s;
  // Remove the fingertip devices' magnets' predicted field from the magnetometer samples (loop stage
  // remove_device_field; engine/hand/device_field.h), for the fingers that carry a scene device.
  bool device_compensation = false;
  TrackerSpec tracker;
  SourceLocation where;
};

struct GloveSpec {
  DriverSpec driver;  // default "sim"
  OptionMap options;  // validated against the driver's declared keys
  // How late the IMU's samples are (the MPU6050's low-pass filter as the firmware sets it)
  double imu_delay_s = kMpu6050Dlpf3Delay_s;
  SourceLocation where;
};

struct FilterSpec {
  std::string name = "gn-cf";  // a filter of engine/fusion's registry (fusion::filter_names())
  ParamMap params;             // KEY: number; validated against the registry's declarations
  SourceLocation where;
};

struct DeviceSpec {
  Finger finger = Finger::kIndex;
  DriverSpec driver;  // default "sim"
  OptionMap options;  // driver options, validated against the driver's declared keys
  ParamMap geometry;  // overrides of the 3-wire platform geometry; validated by engine/device
  double max_force_N = 1.5;
  std::string calibration_file;  // optional per-device servo calibration (JSON), resolved against the scene dir
  SourceLocation calibration_where;
  SourceLocation where;
};

// ---------------------------------------------------------------------------------------------------
// Loop, outputs, script

enum class ClockKind { kRealtime, kOffline };
inline constexpr std::array<const char*, 2> kClockNames = {"realtime", "offline"};

// loop.watchdog (engine/loop/watchdog.h; the names in the order of loop::WatchdogPolicy)
enum class WatchdogPolicy { kRecover, kLatch };
inline constexpr std::array<const char*, 2> kWatchdogPolicyNames = {"recover", "latch"};
struct WatchdogSpec {
  int misses = 10;  // consecutive deadline misses that trip it
  WatchdogPolicy policy = WatchdogPolicy::kRecover;
  double stable_s = 0.5;  // s without a miss before recovering
  double ramp_s = 0.25;   // s of force ramp after recovering
  int max_trips = 3;      // the trip that latches
};
// loop.realtime (engine/loop/realtime.h)
struct RealtimeSpec {
  int priority = 0;  // SCHED_FIFO priority; 0 = normal scheduling
  bool lock_memory = false;
  int cpu = -1;  // -1 = any
  int stack_kib = 0;
};

struct LoopSpec {
  double rate_hz = 1000.0;
  ClockKind clock = ClockKind::kRealtime;
  double duration_s = 0.0;  // 0 = until stopped (SIGINT/SIGTERM, or the end of a replay/script)
  uint64_t seed = 1;
  int spawn_slots = 16;  // entities clients may add while the loop runs (SPAWN_ENTITY, engine/publish)
  WatchdogSpec watchdog;
  RealtimeSpec realtime;
  SourceLocation where;
};

struct DdsSpec {
  bool enabled = false;
  int domain_id = 0;        // 0..232
  ParamMap topic_rates_hz;  // topic name → publish rate (Hz); validated by engine/publish
  ParamMap publish;         // leases, deadline, command rate limit (number each); validated by engine/publish
  SourceLocation where;
};

struct OutputsSpec {
  std::string record_dir;  // empty = no recording; relative paths are relative to the working directory
  bool plots = false;      // draw plots of the recording at the end of the run
  DdsSpec dds;
  SourceLocation where;
};

// Scripted fingertip trajectories in the world frame, for force-rendering runs without a glove.
struct Waypoint {
  double t_s = 0.0;
  Vec3 p_W_m = Vec3::Zero();
};

enum class ScriptMotion { kWaypoints, kPress, kSlide };
inline constexpr std::array<const char*, 3> kScriptMotionNames = {"waypoints", "press", "slide"};

struct FingerScript {
  ScriptMotion motion = ScriptMotion::kWaypoints;
  std::vector<Waypoint> waypoints;  // kWaypoints: t strictly increasing, linear interpolation, hold at ends
  Vec3 start_W_m = Vec3::Zero();    // press/slide: starting fingertip position
  double depth_m = 0.01;            // press: travel down along -z; slide: travel along +x
  double period_s = 2.0;            // press/slide: one down-up (there-back) cycle, repeated
  SourceLocation where;
};

struct ScriptSpec {
  std::array<std::optional<FingerScript>, kNumFingers> fingers;
  SourceLocation where;

  bool empty() const {
    for (const auto& f : fingers)
      if (f) return false;
    return true;
  }
};

// Fingertip position of a script at time t. Allocation-free: safe on the real-time path.
Vec3 script_position(const FingerScript& s, double t_s);

// ---------------------------------------------------------------------------------------------------

// One entry of `hands:` (a scene with two hands): that hand's own sections, as a one-hand scene has
// them at the top level.
struct HandEntrySpec {
  HandSpec hand;
  GloveSpec glove;
  FilterSpec filter;
  std::vector<DeviceSpec> devices;
  SourceLocation where;
};

inline constexpr int kMaxSceneHands = 2;

struct SceneSpec {
  std::string file;                           // path of the scene file as given
  std::string text;                           // the file as read (recorded verbatim in run directories)
  std::string name;                           // optional `name:`; defaults to the file's stem
  std::string description;                    // optional
  std::map<std::string, Material> materials;  // the `materials:` map
  std::vector<Entity> entities;
  HandSpec hand;
  GloveSpec glove;
  FilterSpec filter;
  std::vector<DeviceSpec> devices;
  LoopSpec loop;
  OutputsSpec outputs;
  std::optional<ScriptSpec> script;
  // `hands:` with two entries: the second hand (the first is hand/glove/filter/devices above)
  std::vector<HandEntrySpec> more_hands;

  int hand_count() const { return 1 + static_cast<int>(more_hands.size()); }
  const Entity* find_entity(const std::string& entity_name) const;
};

// Hand `index` (0-based, < hand_count()) of a scene as a one-hand scene: that hand's sections in
// hand/glove/filter/devices, more_hands empty. A script moves the first hand's fingertips only: the
// other hands' have none.
SceneSpec one_hand(const SceneSpec& spec, int index);

}  // namespace hapticd::scene
