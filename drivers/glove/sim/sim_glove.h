// The simulated glove: a GloveDriver that turns a ground-truth hand motion into the raw counts the
// paper's glove would send (one MPU6050 + HMC5883L per sensor of the layout), with the ground truth
// alongside. Physics per sample at time t (sensor S on segment G, pose from engine/hand's FK):
//   gyroscope      ω_S: body rate of S (4th-order central differences of R_WS over t ± 2h)
//   accelerometer  f_S = R_SW·(a_W(p_S) − g_W), g_W = (0, 0, −9.80665): reads +1 g up at rest
//   magnetometer   B_S = R_SW·(Earth + room distortion + Σ fingertip-device dipoles)(p_S)
// then the chips' error models (sensor_model.h), quantisation, saturation; the magnetometer samples at
// its own rate (75 Hz) and holds its value in between (kMagFresh only on a new sample).
// Time: sample k is taken at t_k = k / rate. read() produces every sample up to the time of its clock:
// in offline runs the loop's clock (set_clock), otherwise the steady clock since start().
// Deterministic: the same options and seed give the same frames for the same sequence of clock values;
// the noise of sample k does not depend on how the reads were batched.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <string>

#include "drivers/glove/sim/field.h"
#include "drivers/glove/sim/motions.h"
#include "drivers/glove/sim/rigid_motion.h"
#include "drivers/glove/sim/sensor_model.h"
#include "engine/core/glove_driver.h"
#include "engine/hand/hand_model.h"
#include "engine/hand/kinematics.h"
#include "engine/scene/driver_options.h"

namespace hapticd::glove::sim {

// Options of `glove: {driver: sim, options: {...}}`. The initialisers are the defaults; each option's key,
// type, unit and range are declared once in sim_glove.cpp (sim_glove_driver(), the scene README's table).
struct SimGloveOptions {
  uint64_t seed = 1;
  std::string motion = "still";  // motions.h names, joined with '+'
  MotionParams motion_params{};
  bool repeat = false;        // loop the motion (every motion starts and ends at the same rest)
  double rate_Hz = 1000.0;    // accelerometer/gyroscope sample rate = frame rate
  bool noise = true;          // white noise and gyroscope bias random walk
  bool imperfections = true;  // unit-to-unit bias/scale/cross-axis, sensor misplacement, mag phase
  Mpu6050Params imu{};
  Hmc5883lParams mag{};
  SensorRanges ranges{};  // the paper's: ±2 g, ±250 °/s, ±1.3 Ga
  RoomField room{};       // Earth (Siena) + static distortion
  // fingertip devices: "auto" (fingers whose layout has a sensor on a device), "none", "all",
  // or a comma list ("thumb,index")
  std::string devices = "auto";
  double dipole_moment_Am2 = 0.005;    // servo motors' effective moment (notes §4: 0.005–0.03)
  Vec3 dipole_axis_G = Vec3::UnitZ();  // moment direction in the carrying segment's frame
  // dipole position: from the sensor on the device when there is one, else from the distal segment's
  // middle (segment frame G, m)
  Vec3 dipole_offset_from_sensor_m = Vec3(0.020, 0.0, 0.0);
  Vec3 dipole_offset_from_distal_m = Vec3(0.0, 0.0, 0.012);
  double motor_activity_gain = 0.2;  // moment × (1 + gain · activity), activity ∈ [0, 1]
  double misplacement_mm = 1.0;      // 1σ sensor position error on its segment, per axis
  double misplacement_deg = 2.0;     // 1σ sensor mounting rotation error, per axis
  double length_error = 0.0;         // 1σ relative error of the true segment lengths vs the scene's model
  double stencil_step_s = kDefaultStencilStep_s;
};

// The sim glove's declaration for the scene parser: its options with types, units, ranges and the
// defaults of SimGloveOptions (drivers/driver_catalog.cpp hands it to the parser).
const scene::DriverDecl& sim_glove_driver();

// Parses the scene's option map (values as strings; vectors "x,y,z" or "[x, y, z]") against the same
// declarations. Throws InputError naming the key for an unknown key or a bad value.
SimGloveOptions parse_sim_glove_options(const std::map<std::string, std::string>& kv);

// Ground truth of one sample (exact, before the sensor error models).
struct SimTruth {
  uint64_t sample_index = 0;
  double t_s = 0.0;
  Pose X_WP = Pose::Identity();
  hand::JointAngles q{};
  uint8_t sensor_count = 0;
  std::array<Quat, kMaxSensors> q_WS{};
  std::array<Vec3, kMaxSensors> p_W_sensor{};
  std::array<Vec3, kMaxSensors> w_S_rad_s{};
  std::array<Vec3, kMaxSensors> f_S_m_s2{};
  std::array<Vec3, kMaxSensors> B_S_uT{};
  std::array<Vec3, kNumFingers> p_W_tip{};
};

// A fingertip device's magnet, carried by a segment.
struct SimDevice {
  bool present = false;
  int segment = -1;
  Vec3 p_G_m = Vec3::Zero();
  Vec3 m_G_Am2 = Vec3::Zero();
};

class SimGlove final : public GloveDriver {
 public:
  // nominal: the scene's hand model (side, lengths, layout). The glove simulates the true hand: the
  // nominal one with length_error applied, and its sensors misplaced by the options.
  SimGlove(const hand::HandModel& nominal, SimGloveOptions options);
  // With a motion given directly (options.motion is then only its name in describe()).
  SimGlove(const hand::HandModel& nominal, SimGloveOptions options, MotionPtr motion);

  void start() override;
  void stop() noexcept override;
  int read(GloveFrame* out, int max_frames) noexcept override;
  GloveHealth health() const noexcept override { return health_; }
  std::string describe() const override;
  // The options' ranges: the counts saturate at them (sensor_model) and the run decodes with them.
  std::optional<SensorRanges> sensor_ranges() const override { return opt_.ranges; }

  // Time source for read(), seconds since the run started. Off the real-time path.
  void set_clock(std::function<double()> now_s) { clock_ = std::move(now_s); }
  // The loop's convention (the runner reads once per tick): read call k happens at t = k / loop_rate_hz.
  // Offline runs are then deterministic, real-time runs follow the loop's clock. Set before start().
  void use_tick_clock(double loop_rate_hz);
  // Produces the samples with t_k ≤ t_s not yet produced (newest max_frames of them, oldest first)
  // and, if truth is given, their ground truth. Real-time safe.
  int read_until(double t_s, GloveFrame* out, SimTruth* truth, int max_frames) noexcept;
  // Ground truth of the newest sample produced.
  const SimTruth& last_truth() const noexcept { return last_truth_; }

  // Ground truth at any time, without advancing the glove (off the real-time path is fine too).
  void truth_at(double t_s, SimTruth& out) const noexcept;

  // Motor activity of the device on finger f, 0 (off) … 1 (full current). Thread-safe, real-time safe.
  void set_motor_activity(Finger f, double activity) noexcept;

  const SimGloveOptions& options() const noexcept { return opt_; }
  const hand::HandModel& true_model() const noexcept { return model_; }
  const Motion& motion() const noexcept { return *motion_; }
  double motion_duration_s() const noexcept { return motion_->duration_s(); }
  int sensor_count() const noexcept { return model_.layout.count; }
  const SensorErrors& sensor_errors(int i) const noexcept { return errors_[static_cast<size_t>(i)]; }
  const Pose& true_X_GS(int i) const noexcept { return X_GS_[static_cast<size_t>(i)]; }
  const SimDevice& device(Finger f) const noexcept { return devices_[static_cast<size_t>(f)]; }

 private:
  // One point of the kinematics stencil: the motion, the hand's segments and the sensors' poses at t_s.
  struct StencilPoint {
    double t_s = 0.0;
    bool valid = false;
    uint64_t used_by_frame = 0;  // stencil_reads_ when a frame last read it (the least recent is overwritten)
    MotionSample motion;
    hand::HandPose pose;                   // segments and fingertips (no OpenXR joints)
    std::array<Pose, kMaxSensors> X_WS{};  // every sensor: X_WG of its segment · X_GS
  };
  using StencilPoses = std::array<const StencilPoint*, kStencil>;
  double wrapped(double t_s) const noexcept;  // t_s within the motion when it repeats
  // The stencil's sample time of point k at any t_s (wrapped).
  double stencil_time(double t_s, int k) const noexcept;
  void stencil_point(double tk_s, StencilPoint& p) const noexcept;
  // The stencil at t_s from the cache: consecutive frames at the stencil step share four of their five
  // points, so a point whose time matches bit for bit is reused (the same numbers) and only the others
  // are computed, into the points no frame read longest.
  void kinematics_at(double t_s, uint64_t frame, StencilPoses& poses, MotionSample& centre) noexcept;
  void physics(const StencilPoses& poses, const MotionSample& centre, double t_s, SimTruth& truth) const noexcept;
  void produce(uint64_t k, GloveFrame* frame, SimTruth* truth) noexcept;
  // The IMU's input imu.delay_s before sample k (its low-pass filter's delay): the specific force and
  // rate of sensor s, linear between the recent samples' truth (imu_history_).
  void delayed_imu_input(uint64_t k, int s, Vec3& f_S_m_s2, Vec3& w_S_rad_s) const noexcept;

  SimGloveOptions opt_;
  hand::HandModel model_;
  MotionPtr motion_;
  std::array<Pose, kMaxSensors> X_GS_{};
  std::array<SensorErrors, kMaxSensors> errors_{};
  std::array<double, kMaxSensors> mag_phase_{};
  std::array<SimDevice, kNumFingers> devices_{};
  std::array<std::atomic<double>, kNumFingers> activity_{};

  // running state
  std::array<SensorChannelState, kMaxSensors> channel_{};
  std::array<Rng, kMaxSensors> noise_rng_{};
  uint64_t next_k_ = 0;
  bool started_ = false;
  std::chrono::steady_clock::time_point start_time_{};
  std::function<double()> clock_;
  double tick_rate_hz_ = 0.0;  // > 0: the tick clock
  uint64_t reads_ = 0;
  GloveHealth health_{};
  SimTruth last_truth_{};
  // the recent samples' IMU truth, slot k % kImuHistory (for the low-pass delay)
  static constexpr int kImuHistory = 64;
  struct ImuTruth {
    uint64_t k = UINT64_MAX;  // the sample it holds (UINT64_MAX: none)
    std::array<Vec3, kMaxSensors> f_S_m_s2{}, w_S_rad_s{};
  };
  std::array<ImuTruth, kImuHistory> imu_history_{};
  // scratch (preallocated: read() allocates nothing)
  std::array<StencilPoint, 2 * kStencil> stencil_cache_{};
  // stencil step = sample period: a frame's stencil points are the times of samples k − 2 … k + 2
  bool stencil_on_sample_grid_ = false;
  uint64_t stencil_reads_ = 0;  // frames that read the cache
  GloveFrame scratch_frame_{};
  SimTruth scratch_truth_{};
};

// Which fingers carry a device for an option value and layout. Throws InputError for a bad value.
std::array<bool, kNumFingers> parse_device_fingers(const std::string& value, const hand::SensorLayout& layout);

}  // namespace hapticd::glove::sim
