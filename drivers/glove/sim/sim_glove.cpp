#include "drivers/glove/sim/sim_glove.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "engine/core/error.h"

namespace hapticd::glove::sim {

namespace {

// Stream ids of the seeded generators (one stream per purpose and sensor: adding a sensor or an
// option never shifts another stream).
constexpr uint64_t kStreamErrors = 0x100;
constexpr uint64_t kStreamNoise = 0x200;
constexpr uint64_t kStreamPlacement = 0x300;
constexpr uint64_t kStreamLengths = 0x400;

const Vec3 kGravity_W(0.0, 0.0, -kStandardGravity_m_s2);

Mat3 exp_so3(const Vec3& r) {
  const double a = r.norm();
  if (a < 1e-300) return Mat3::Identity();
  return Eigen::AngleAxisd(a, r / a).toRotationMatrix();
}

// The true hand: the nominal one with every segment length scaled by (1 + length_error·N(0,1)),
// its layout rebuilt so the mounts sit where they would on that hand.
hand::HandModel true_hand(const hand::HandModel& nominal, const SimGloveOptions& o) {
  hand::HandModel m = nominal;
  if (o.length_error > 0.0) {
    Rng rng(stream_seed(o.seed, kStreamLengths));
    for (auto& d : m.digits)
      for (double& L : d.length_m) L *= std::max(0.5, 1.0 + rng.normal(o.length_error));
    m.layout = hand::make_layout(nominal.layout.id, m);
  }
  return m;
}

}  // namespace

std::array<bool, kNumFingers> parse_device_fingers(const std::string& value, const hand::SensorLayout& layout) {
  std::array<bool, kNumFingers> on{};
  if (value == "none" || value.empty()) return on;
  if (value == "all") {
    on.fill(true);
    return on;
  }
  if (value == "auto") {
    for (int f = 0; f < kNumFingers; ++f) on[static_cast<size_t>(f)] = hand::device_sensor(layout, static_cast<Finger>(f)) >= 0;
    return on;
  }
  std::stringstream ss(value);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item.erase(std::remove(item.begin(), item.end(), ' '), item.end());
    const auto it = std::find(kFingerNames.begin(), kFingerNames.end(), item);
    if (it == kFingerNames.end()) throw InputError("devices: unknown finger '" + item + "' (none, auto, all or e.g. thumb,index)");
    on[static_cast<size_t>(it - kFingerNames.begin())] = true;
  }
  return on;
}

SimGlove::SimGlove(const hand::HandModel& nominal, SimGloveOptions options) : SimGlove(nominal, std::move(options), nullptr) {}

SimGlove::SimGlove(const hand::HandModel& nominal, SimGloveOptions options, MotionPtr motion)
    : opt_(std::move(options)), model_(true_hand(nominal, opt_)), motion_(std::move(motion)) {
  if (!(opt_.rate_Hz > 0.0 && opt_.rate_Hz <= 8000.0)) throw InputError("sim glove: rate_hz must be in (0, 8000]");
  if (!(opt_.mag.rate_Hz > 0.0 && opt_.mag.rate_Hz <= opt_.rate_Hz)) throw InputError("sim glove: mag_rate_hz must be in (0, rate_hz]");
  if (!(opt_.stencil_step_s > 0.0 && opt_.stencil_step_s < 0.1)) throw InputError("sim glove: stencil_step_s must be in (0, 0.1)");
  if (!motion_) {
    MotionParams mp = opt_.motion_params;
    mp.seed = opt_.seed;
    motion_ = make_motion(opt_.motion, model_, mp);
  }

  const int n = model_.layout.count;
  for (int i = 0; i < n; ++i) {
    const size_t s = static_cast<size_t>(i);
    X_GS_[s] = model_.layout.sensors[s].X_GS;
    if (opt_.imperfections) {
      Rng place(stream_seed(opt_.seed, kStreamPlacement + s));
      Pose d = Pose::Identity();
      d.linear() = exp_so3(place.normal3(deg_to_rad(opt_.misplacement_deg)));
      d.translation() = place.normal3(opt_.misplacement_mm * 1e-3);
      X_GS_[s] = X_GS_[s] * d;
      Rng err(stream_seed(opt_.seed, kStreamErrors + s));
      errors_[s] = draw_sensor_errors(opt_.imu, opt_.mag, err);
      mag_phase_[s] = place.uniform01();
    }
  }

  const std::array<bool, kNumFingers> on = parse_device_fingers(opt_.devices, model_.layout);
  for (int f = 0; f < kNumFingers; ++f) {
    activity_[static_cast<size_t>(f)].store(0.0, std::memory_order_relaxed);
    if (!on[static_cast<size_t>(f)]) continue;
    SimDevice& d = devices_[static_cast<size_t>(f)];
    d.present = true;
    d.m_G_Am2 = opt_.dipole_axis_G.normalized() * opt_.dipole_moment_Am2;
    // the device carries its sensor when the layout puts one on it; otherwise it sits on the distal phalanx
    const int carrier = hand::device_sensor(model_.layout, static_cast<Finger>(f));
    if (carrier >= 0) {
      d.segment = model_.layout.sensors[static_cast<size_t>(carrier)].segment;
      d.p_G_m = X_GS_[static_cast<size_t>(carrier)].translation() + opt_.dipole_offset_from_sensor_m;
    } else {
      d.segment = hand::segment_index(static_cast<Finger>(f), 2);
      d.p_G_m = Vec3(0.5 * model_.digits[static_cast<size_t>(f)].length_m[2], 0.0, 0.0) + opt_.dipole_offset_from_distal_m;
    }
  }
  // noise streams are (re)seeded in start(); seed them here too so read_until works without start()
  for (int i = 0; i < kMaxSensors; ++i) noise_rng_[static_cast<size_t>(i)].reseed(stream_seed(opt_.seed, kStreamNoise + static_cast<uint64_t>(i)));
}

void SimGlove::start() {
  for (int i = 0; i < kMaxSensors; ++i) {
    noise_rng_[static_cast<size_t>(i)].reseed(stream_seed(opt_.seed, kStreamNoise + static_cast<uint64_t>(i)));
    channel_[static_cast<size_t>(i)] = SensorChannelState{};
  }
  next_k_ = 0;
  reads_ = 0;
  health_ = GloveHealth{};
  health_.connected = true;
  started_ = true;
  start_time_ = std::chrono::steady_clock::now();
}

void SimGlove::stop() noexcept {
  started_ = false;
  health_.connected = false;
}

std::string SimGlove::describe() const {
  std::ostringstream s;
  s << "sim:" << opt_.motion << "@" << opt_.rate_Hz << "Hz seed=" << opt_.seed << " layout=" << hand::layout_name(model_.layout.id);
  return s.str();
}

void SimGlove::set_motor_activity(Finger f, double activity) noexcept {
  activity_[static_cast<size_t>(f)].store(std::clamp(activity, 0.0, 1.0), std::memory_order_relaxed);
}

void SimGlove::use_tick_clock(double loop_rate_hz) {
  if (!(loop_rate_hz > 0.0)) throw InputError("sim glove: the loop rate must be > 0");
  tick_rate_hz_ = loop_rate_hz;
  clock_ = nullptr;
}

int SimGlove::read(GloveFrame* out, int max_frames) noexcept {
  double t = 0.0;
  if (tick_rate_hz_ > 0.0) {
    t = static_cast<double>(reads_++) / tick_rate_hz_;
  } else if (clock_) {
    t = clock_();
  } else {
    t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time_).count();
  }
  return read_until(t, out, nullptr, max_frames);
}

void SimGlove::kinematics_at(double t, std::array<hand::HandPose, kStencil>& poses, MotionSample& centre) const noexcept {
  const double T = motion_->duration_s();
  const double h = opt_.stencil_step_s;
  for (int k = 0; k < kStencil; ++k) {
    double tk = t + (k - 2) * h;
    if (opt_.repeat && T > 0.0) tk = tk - T * std::floor(tk / T);
    MotionSample m;
    motion_->sample(tk, m);
    hand::forward_kinematics(model_, m.q, m.X_WP, poses[static_cast<size_t>(k)]);
    if (k == 2) centre = m;
  }
}

void SimGlove::physics(const std::array<hand::HandPose, kStencil>& poses, const MotionSample& centre, double t,
                       SimTruth& truth) const noexcept {
  const double h = opt_.stencil_step_s;
  truth.t_s = t;
  truth.X_WP = centre.X_WP;
  truth.q = centre.q;
  const int n = model_.layout.count;
  truth.sensor_count = static_cast<uint8_t>(n);
  const hand::HandPose& P = poses[2];
  for (int f = 0; f < kNumFingers; ++f) truth.p_W_tip[static_cast<size_t>(f)] = P.p_W_tip[static_cast<size_t>(f)];

  // the devices' dipoles in W at t
  std::array<Vec3, kNumFingers> m_W{}, p_W_dev{};
  for (size_t f = 0; f < kNumFingers; ++f) {
    const SimDevice& d = devices_[f];
    if (!d.present) continue;
    const Pose& X = P.X_WG[static_cast<size_t>(d.segment)];
    const double scale = 1.0 + opt_.motor_activity_gain * activity_[f].load(std::memory_order_relaxed);
    m_W[f] = X.linear() * d.m_G_Am2 * scale;
    p_W_dev[f] = X * d.p_G_m;
  }

  for (int i = 0; i < n; ++i) {
    const size_t s = static_cast<size_t>(i);
    const size_t seg = static_cast<size_t>(model_.layout.sensors[s].segment);
    std::array<Pose, kStencil> X_WS;
    for (size_t k = 0; k < kStencil; ++k) X_WS[k] = poses[k].X_WG[seg] * X_GS_[s];
    const FrameMotion fm = frame_motion(X_WS, h);
    const Mat3 R_SW = fm.R_WF.transpose();
    Vec3 B_W = opt_.room.field_W_uT(fm.p_W);
    for (size_t f = 0; f < kNumFingers; ++f)
      if (devices_[f].present) B_W += dipole_field_W_uT(m_W[f], p_W_dev[f], fm.p_W);
    truth.q_WS[s] = Quat(fm.R_WF).normalized();
    truth.p_W_sensor[s] = fm.p_W;
    truth.w_S_rad_s[s] = fm.w_F;
    truth.f_S_m_s2[s] = R_SW * (fm.a_W - kGravity_W);
    truth.B_S_uT[s] = R_SW * B_W;
  }
}

void SimGlove::truth_at(double t_s, SimTruth& out) const noexcept {
  std::array<hand::HandPose, kStencil> poses;
  MotionSample centre;
  kinematics_at(t_s, poses, centre);
  physics(poses, centre, t_s, out);
  out.sample_index = 0;
}

void SimGlove::produce(uint64_t k, GloveFrame* frame, SimTruth* truth) noexcept {
  const double t = static_cast<double>(k) / opt_.rate_Hz;
  const double dt = 1.0 / opt_.rate_Hz;
  MotionSample centre;
  kinematics_at(t, poses_, centre);
  SimTruth& tr = truth ? *truth : scratch_truth_;
  physics(poses_, centre, t, tr);
  tr.sample_index = k;

  GloveFrame& F = frame ? *frame : scratch_frame_;
  F.glove_time_us = static_cast<uint64_t>(std::llround(t * 1e6));
  F.sequence = static_cast<uint32_t>(k);
  F.host_time_ns = 0;
  const int n = model_.layout.count;
  F.sensor_count = static_cast<uint8_t>(n);
  for (int i = 0; i < n; ++i) {
    const size_t s = static_cast<size_t>(i);
    RawSensorSample& out = F.sensors[s];
    SensorChannelState& st = channel_[s];
    Rng& rng = noise_rng_[s];
    out.sensor_id = static_cast<uint8_t>(i);
    const MpuCounts mpu = mpu6050_counts(tr.f_S_m_s2[s], tr.w_S_rad_s[s], errors_[s], opt_.imu, opt_.ranges, opt_.noise, dt, st, rng);
    out.acc = mpu.acc;
    out.gyr = mpu.gyr;
    out.temp = mpu.temp;
    uint8_t status = kSensorPresent | kImuFresh;
    // the magnetometer's own sample clock, with a per-sensor phase (its oscillator is not the MPU's)
    const auto j = static_cast<int64_t>(std::floor(t * opt_.mag.rate_Hz + mag_phase_[s]));
    if (j > st.mag_sample_index) {
      const MagCounts mc = hmc5883l_counts(tr.B_S_uT[s], errors_[s], opt_.mag, opt_.ranges, opt_.noise, rng);
      st.mag_held = mc.mag;
      st.mag_overflow_held = mc.overflow;
      st.mag_sample_index = j;
      status |= kMagFresh;
    }
    out.mag = st.mag_held;
    if (st.mag_overflow_held) status |= kMagOverflow;
    out.status = status;
  }
  for (int i = n; i < kMaxSensors; ++i) F.sensors[static_cast<size_t>(i)] = RawSensorSample{};
  ++health_.frames_received;
  account_sensors(health_, F);
  last_truth_ = tr;
}

int SimGlove::read_until(double t_s, GloveFrame* out, SimTruth* truth, int max_frames) noexcept {
  if (max_frames <= 0 || !(t_s >= 0.0)) return 0;
  // samples due: every k with k / rate ≤ t (a hair of tolerance so t = k/rate exactly includes k)
  const double due = std::floor(t_s * opt_.rate_Hz + 1e-9);
  if (due < static_cast<double>(next_k_)) {
    health_.seconds_since_last_frame = t_s - static_cast<double>(next_k_ - 1) / opt_.rate_Hz;
    return 0;
  }
  const uint64_t last = static_cast<uint64_t>(due);
  uint64_t count = last - next_k_ + 1;
  // a long stall (seconds behind): jump ahead rather than simulate it all at once
  const uint64_t max_catch_up = static_cast<uint64_t>(max_frames) + static_cast<uint64_t>(opt_.rate_Hz);
  if (count > max_catch_up) {
    health_.frames_overrun += count - max_catch_up;
    next_k_ = last + 1 - max_catch_up;
    count = max_catch_up;
  }
  const uint64_t keep = std::min<uint64_t>(count, static_cast<uint64_t>(max_frames));
  // older samples than the newest max_frames are simulated (noise and drift stay in order) but dropped
  while (next_k_ + keep <= last) {
    produce(next_k_++, nullptr, nullptr);
    ++health_.frames_overrun;
  }
  int written = 0;
  while (next_k_ <= last) {
    produce(next_k_++, out + written, truth ? truth + written : nullptr);
    ++written;
  }
  health_.seconds_since_last_frame = t_s - static_cast<double>(last) / opt_.rate_Hz;
  return written;
}

// ---- options ------------------------------------------------------------------------------------

namespace {

std::string strip(std::string s) {
  const auto b = s.find_first_not_of(" \t[");
  const auto e = s.find_last_not_of(" \t]");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

double to_double(const std::string& key, const std::string& v) {
  const std::string s = strip(v);
  char* end = nullptr;
  const double d = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(d)) throw InputError("sim glove option '" + key + "': not a number: '" + v + "'");
  return d;
}

Vec3 to_vec3(const std::string& key, const std::string& v) {
  std::stringstream ss(strip(v));
  std::string item;
  Vec3 out;
  int n = 0;
  while (std::getline(ss, item, ',')) {
    if (n >= 3) break;
    out[n++] = to_double(key, item);
  }
  if (n != 3 || std::getline(ss, item, ',')) throw InputError("sim glove option '" + key + "': expected three numbers x,y,z: '" + v + "'");
  return out;
}

bool to_bool(const std::string& key, const std::string& v) {
  const std::string s = strip(v);
  if (s == "true" || s == "on" || s == "yes" || s == "1") return true;
  if (s == "false" || s == "off" || s == "no" || s == "0") return false;
  throw InputError("sim glove option '" + key + "': expected true/false: '" + v + "'");
}

double positive(const std::string& key, double d) {
  if (!(d > 0.0)) throw InputError("sim glove option '" + key + "': must be > 0");
  return d;
}
double non_negative(const std::string& key, double d) {
  if (!(d >= 0.0)) throw InputError("sim glove option '" + key + "': must be ≥ 0");
  return d;
}

}  // namespace

SimGloveOptions parse_sim_glove_options(const std::map<std::string, std::string>& kv) {
  SimGloveOptions o;
  for (const auto& [key, v] : kv) {
    const auto num = [&] { return to_double(key, v); };
    if (key == "seed") {
      const double d = num();
      if (d < 0 || d != std::floor(d) || d > 9.0e15) throw InputError("sim glove option 'seed': a non-negative integer");
      o.seed = static_cast<uint64_t>(d);
    } else if (key == "motion") {
      o.motion = strip(v);
    } else if (key == "duration_s") {
      o.motion_params.duration_s = non_negative(key, num());
    } else if (key == "repeat") {
      o.repeat = to_bool(key, v);
    } else if (key == "heading_deg") {
      o.motion_params.heading_deg = num();
    } else if (key == "palm_position_m") {
      o.motion_params.p_W_palm = to_vec3(key, v);
    } else if (key == "eight_length_m") {
      o.motion_params.eight_length_m = positive(key, num());
    } else if (key == "eight_follow_gain") {
      o.motion_params.eight_follow_gain = num();
    } else if (key == "transition_s") {
      o.motion_params.transition_s = positive(key, num());
    } else if (key == "rate_hz") {
      o.rate_Hz = positive(key, num());
    } else if (key == "noise") {
      o.noise = to_bool(key, v);
    } else if (key == "imperfections") {
      o.imperfections = to_bool(key, v);
    } else if (key == "magnitude_uT") {
      o.room.earth.magnitude_uT = non_negative(key, num());
    } else if (key == "inclination_deg") {
      o.room.earth.inclination_deg = num();
    } else if (key == "declination_deg") {
      o.room.earth.declination_deg = num();
    } else if (key == "distortion_uT") {
      o.room.offset_W_uT = to_vec3(key, v);
    } else if (key == "world_dipole_position_m") {
      o.room.dipoles[0].p_W_m = to_vec3(key, v);
      o.room.dipole_count = 1;
    } else if (key == "world_dipole_moment_Am2") {
      o.room.dipoles[0].m_W_Am2 = to_vec3(key, v);
      o.room.dipole_count = 1;
    } else if (key == "devices") {
      o.devices = strip(v);
    } else if (key == "dipole_moment_Am2") {
      o.dipole_moment_Am2 = non_negative(key, num());
    } else if (key == "dipole_axis") {
      o.dipole_axis_G = to_vec3(key, v);
      if (o.dipole_axis_G.norm() < 1e-9) throw InputError("sim glove option 'dipole_axis': zero vector");
    } else if (key == "dipole_offset_mm") {
      o.dipole_offset_from_sensor_m = to_vec3(key, v) * 1e-3;
    } else if (key == "dipole_offset_distal_mm") {
      o.dipole_offset_from_distal_m = to_vec3(key, v) * 1e-3;
    } else if (key == "motor_activity_gain") {
      o.motor_activity_gain = non_negative(key, num());
    } else if (key == "misplacement_mm") {
      o.misplacement_mm = non_negative(key, num());
    } else if (key == "misplacement_deg") {
      o.misplacement_deg = non_negative(key, num());
    } else if (key == "length_error") {
      o.length_error = non_negative(key, num());
    } else if (key == "acc_range_g") {
      const double g = num();
      const int idx = g == 2 ? 0 : g == 4 ? 1 : g == 8 ? 2 : g == 16 ? 3 : -1;
      if (idx < 0) throw InputError("sim glove option 'acc_range_g': one of 2, 4, 8, 16");
      o.ranges.acc = static_cast<AccRange>(idx);
    } else if (key == "gyro_range_dps") {
      const double d = num();
      const int idx = d == 250 ? 0 : d == 500 ? 1 : d == 1000 ? 2 : d == 2000 ? 3 : -1;
      if (idx < 0) throw InputError("sim glove option 'gyro_range_dps': one of 250, 500, 1000, 2000");
      o.ranges.gyro = static_cast<GyroRange>(idx);
    } else if (key == "mag_gain_Ga") {
      const double g = num();
      constexpr double table[8] = {0.88, 1.3, 1.9, 2.5, 4.0, 4.7, 5.6, 8.1};
      int idx = -1;
      for (int i = 0; i < 8; ++i)
        if (std::abs(g - table[i]) < 1e-9) idx = i;
      if (idx < 0) throw InputError("sim glove option 'mag_gain_Ga': one of 0.88, 1.3, 1.9, 2.5, 4.0, 4.7, 5.6, 8.1");
      o.ranges.mag = static_cast<MagGain>(idx);
    } else if (key == "mag_rate_hz") {
      o.mag.rate_Hz = positive(key, num());
    } else if (key == "gyro_bias_dps") {
      o.imu.gyr_bias_dps = non_negative(key, num());
    } else if (key == "gyro_noise_dps_rtHz") {
      o.imu.gyr_noise_dps_rtHz = non_negative(key, num());
    } else if (key == "gyro_bias_walk_dps_rtS") {
      o.imu.gyr_bias_walk_dps_rtS = non_negative(key, num());
    } else if (key == "acc_noise_ug_rtHz") {
      o.imu.acc_noise_ug_rtHz = non_negative(key, num());
    } else if (key == "mag_noise_uT") {
      o.mag.noise_uT = non_negative(key, num());
    } else if (key == "mag_bias_uT") {
      o.mag.bias_uT = non_negative(key, num());
    } else if (key == "temperature_C") {
      o.imu.temperature_C = num();
    } else if (key == "stencil_step_s") {
      o.stencil_step_s = positive(key, num());
    } else {
      throw InputError("sim glove: unknown option '" + key + "' (see drivers/glove/sim/README.md)");
    }
  }
  return o;
}

}  // namespace hapticd::glove::sim
