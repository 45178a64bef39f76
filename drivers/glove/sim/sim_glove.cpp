#include "drivers/glove/sim/sim_glove.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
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
    for (int f = 0; f < kNumFingers; ++f)
      on[static_cast<size_t>(f)] = hand::device_sensor(layout, static_cast<Finger>(f)) >= 0;
    return on;
  }
  std::stringstream ss(value);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item.erase(std::remove(item.begin(), item.end(), ' '), item.end());
    const auto it = std::find(kFingerNames.begin(), kFingerNames.end(), item);
    if (it == kFingerNames.end())
      throw InputError("devices: unknown finger '" + item + "' (none, auto, all or e.g. thumb,index)");
    on[static_cast<size_t>(it - kFingerNames.begin())] = true;
  }
  return on;
}

SimGlove::SimGlove(const hand::HandModel& nominal, SimGloveOptions options)
    : SimGlove(nominal, std::move(options), nullptr) {}

SimGlove::SimGlove(const hand::HandModel& nominal, SimGloveOptions options, MotionPtr motion)
    : opt_(std::move(options)), model_(true_hand(nominal, opt_)), motion_(std::move(motion)) {
  if (!(opt_.rate_Hz > 0.0 && opt_.rate_Hz <= 8000.0)) throw InputError("sim glove: rate_hz must be in (0, 8000]");
  if (!(opt_.imu.delay_s >= 0.0 && opt_.imu.delay_s * opt_.rate_Hz <= kImuHistory - 2))
    throw InputError("sim glove: imu_delay_s × rate_hz must be in [0, " + std::to_string(kImuHistory - 2) +
                     "] (the samples it keeps); imu_delay_s is " + std::to_string(opt_.imu.delay_s) + " s");
  if (!(opt_.mag.rate_Hz > 0.0 && opt_.mag.rate_Hz <= opt_.rate_Hz))
    throw InputError("sim glove: mag_rate_hz must be in (0, rate_hz]");
  if (!(opt_.stencil_step_s > 0.0 && opt_.stencil_step_s < 0.1))
    throw InputError("sim glove: stencil_step_s must be in (0, 0.1)");
  stencil_on_sample_grid_ = std::abs(opt_.stencil_step_s * opt_.rate_Hz - 1.0) < 1e-12;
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
      d.p_G_m =
          Vec3(0.5 * model_.digits[static_cast<size_t>(f)].length_m[2], 0.0, 0.0) + opt_.dipole_offset_from_distal_m;
    }
  }
  // noise streams are (re)seeded in start(); seed them here too so read_until works without start()
  for (int i = 0; i < kMaxSensors; ++i)
    noise_rng_[static_cast<size_t>(i)].reseed(stream_seed(opt_.seed, kStreamNoise + static_cast<uint64_t>(i)));
}

void SimGlove::start() {
  for (int i = 0; i < kMaxSensors; ++i) {
    noise_rng_[static_cast<size_t>(i)].reseed(stream_seed(opt_.seed, kStreamNoise + static_cast<uint64_t>(i)));
    channel_[static_cast<size_t>(i)] = SensorChannelState{};
  }
  next_k_ = 0;
  reads_ = 0;
  for (ImuTruth& h : imu_history_) h.k = UINT64_MAX;
  for (StencilPoint& p : stencil_cache_) p.valid = false;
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
  s << "sim:" << opt_.motion << "@" << opt_.rate_Hz << "Hz seed=" << opt_.seed
    << " layout=" << hand::layout_name(model_.layout.id);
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

double SimGlove::wrapped(double t) const noexcept {
  const double T = motion_->duration_s();
  return opt_.repeat && T > 0.0 ? t - T * std::floor(t / T) : t;
}

double SimGlove::stencil_time(double t, int k) const noexcept { return wrapped(t + (k - 2) * opt_.stencil_step_s); }

void SimGlove::stencil_point(double tk, StencilPoint& p) const noexcept {
  motion_->sample(tk, p.motion);
  hand::segment_kinematics(model_, p.motion.q, p.motion.X_WP, p.pose);
  for (int i = 0; i < model_.layout.count; ++i) {
    const auto s = static_cast<size_t>(i);
    p.X_WS[s] = p.pose.X_WG[static_cast<size_t>(model_.layout.sensors[s].segment)] * X_GS_[s];
  }
  p.t_s = tk;
  p.valid = true;
}

void SimGlove::kinematics_at(double t, uint64_t frame, StencilPoses& poses, MotionSample& centre) noexcept {
  const uint64_t stamp = ++stencil_reads_;  // increasing: this frame's points are never the oldest
  std::array<double, kStencil> tk{};
  std::array<StencilPoint*, kStencil> found{};
  for (int k = 0; k < kStencil; ++k) {
    const auto kk = static_cast<size_t>(k);
    // on the sample grid the points are samples' own times, which the next frames meet exactly again
    tk[kk] = stencil_on_sample_grid_ ? wrapped(static_cast<double>(static_cast<int64_t>(frame) + k - 2) / opt_.rate_Hz)
                                     : stencil_time(t, k);
    for (StencilPoint& p : stencil_cache_) {
      if (p.valid && p.t_s == tk[kk]) {  // bit for bit: the same inputs give the same pose
        found[kk] = &p;
        p.used_by_frame = stamp;
        break;
      }
    }
  }
  for (int k = 0; k < kStencil; ++k) {
    const auto kk = static_cast<size_t>(k);
    if (found[kk] == nullptr) {
      StencilPoint* oldest = &stencil_cache_[0];
      for (StencilPoint& p : stencil_cache_)
        if (p.used_by_frame < oldest->used_by_frame) oldest = &p;
      stencil_point(tk[kk], *oldest);
      oldest->used_by_frame = stamp;
      found[kk] = oldest;
    }
    poses[kk] = found[kk];
  }
  centre = found[2]->motion;
}

void SimGlove::physics(const StencilPoses& poses, const MotionSample& centre, double t,
                       SimTruth& truth) const noexcept {
  const double h = opt_.stencil_step_s;
  truth.t_s = t;
  truth.X_WP = centre.X_WP;
  truth.q = centre.q;
  const int n = model_.layout.count;
  truth.sensor_count = static_cast<uint8_t>(n);
  const hand::HandPose& P = poses[2]->pose;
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
    std::array<Pose, kStencil> X_WS;
    for (size_t k = 0; k < kStencil; ++k) X_WS[k] = poses[k]->X_WS[s];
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
  // computed afresh (const: the cache belongs to the stream)
  std::array<StencilPoint, kStencil> points;
  StencilPoses poses{};
  for (int k = 0; k < kStencil; ++k) {
    stencil_point(stencil_time(t_s, k), points[static_cast<size_t>(k)]);
    poses[static_cast<size_t>(k)] = &points[static_cast<size_t>(k)];
  }
  physics(poses, points[2].motion, t_s, out);
  out.sample_index = 0;
}

void SimGlove::produce(uint64_t k, GloveFrame* frame, SimTruth* truth) noexcept {
  const double t = static_cast<double>(k) / opt_.rate_Hz;
  const double dt = 1.0 / opt_.rate_Hz;
  MotionSample centre;
  StencilPoses poses{};
  kinematics_at(t, k, poses, centre);
  SimTruth& tr = truth ? *truth : scratch_truth_;
  physics(poses, centre, t, tr);
  tr.sample_index = k;
  ImuTruth& slot = imu_history_[k % kImuHistory];
  slot.k = k;
  slot.f_S_m_s2 = tr.f_S_m_s2;
  slot.w_S_rad_s = tr.w_S_rad_s;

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
    Vec3 f_S_m_s2, w_S_rad_s;
    delayed_imu_input(k, i, f_S_m_s2, w_S_rad_s);
    const MpuCounts mpu =
        mpu6050_counts(f_S_m_s2, w_S_rad_s, errors_[s], opt_.imu, opt_.ranges, opt_.noise, dt, st, rng);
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

void SimGlove::delayed_imu_input(uint64_t k, int s, Vec3& f_S_m_s2, Vec3& w_S_rad_s) const noexcept {
  const auto ss = static_cast<size_t>(s);
  const ImuTruth& now = imu_history_[k % kImuHistory];
  f_S_m_s2 = now.f_S_m_s2[ss];
  w_S_rad_s = now.w_S_rad_s[ss];
  const double back = opt_.imu.delay_s * opt_.rate_Hz;  // samples back, ≤ kImuHistory − 2 (constructor)
  if (!(back > 0.0)) return;
  const double x = static_cast<double>(k) - back;  // the delayed instant, in samples
  if (x <= 0.0) {                                  // before the first sample: the motion held at it
    const ImuTruth& first = imu_history_[0];
    if (first.k == 0) f_S_m_s2 = first.f_S_m_s2[ss], w_S_rad_s = first.w_S_rad_s[ss];
    return;
  }
  const auto j = static_cast<uint64_t>(std::floor(x));
  const double a = x - static_cast<double>(j);
  const ImuTruth& h0 = imu_history_[j % kImuHistory];
  const ImuTruth& h1 = imu_history_[(j + 1) % kImuHistory];
  if (h0.k != j || h1.k != j + 1) return;  // not simulated (a jump after a long stall): undelayed
  f_S_m_s2 = (1.0 - a) * h0.f_S_m_s2[ss] + a * h1.f_S_m_s2[ss];
  w_S_rad_s = (1.0 - a) * h0.w_S_rad_s[ss] + a * h1.w_S_rad_s[ss];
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
// Declared once, here: each row is the option's declaration (key, type, unit, range, meaning) and where
// its value goes in SimGloveOptions; the defaults are SimGloveOptions' own initialisers, rendered into
// the declaration. The scene parser validates against sim_glove_driver(), the string parser below
// against the same rows, and tests/scene/readme_schema_test.cpp checks engine/scene/README.md.

namespace {

using scene::OptionDecl;
using scene::OptionType;
namespace opt = scene::option;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Value {
  bool b = false;
  double x = 0.0;  // kInteger and kNumber
  int64_t i = 0;   // kInteger, exact (a seed up to 2^63-1 does not fit a double)
  std::string s;
  std::vector<double> v;
  Vec3 vec3() const { return Vec3(v[0], v[1], v[2]); }
};

struct OptionRow {
  OptionDecl decl;
  void (*set)(SimGloveOptions&, const Value&);
  std::string (*show_default)(const SimGloveOptions&);  // nullptr: decl.default_value as given
};

std::string show(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}
std::string show(const Vec3& v) { return show(v.x()) + ", " + show(v.y()) + ", " + show(v.z()); }
std::string show(bool b) { return b ? "true" : "false"; }

OptionDecl with_default(OptionDecl d, std::string default_value) {
  d.default_value = std::move(default_value);
  return d;
}

template <typename Enum, size_t N>
Enum table_entry(const char* key, double x, const std::array<double, N>& table, const char* names) {
  for (size_t i = 0; i < N; ++i)
    if (std::abs(x - table[i]) < 1e-9) return static_cast<Enum>(i);
  throw InputError(std::string("sim glove option '") + key + "': one of " + names);
}

constexpr std::array<double, 4> kAccRanges_g = {2, 4, 8, 16};
constexpr std::array<double, 4> kGyroRanges_dps = {250, 500, 1000, 2000};
constexpr std::array<double, 8> kMagGains_Ga = {0.88, 1.3, 1.9, 2.5, 4.0, 4.7, 5.6, 8.1};

// In the order of the scene README's table (and of "did you mean" candidates).
const std::vector<OptionRow>& option_rows() {
  using O = SimGloveOptions;
  using V = Value;
  static const std::vector<OptionRow> rows = {
      {opt::integer("seed", 0, static_cast<double>(std::numeric_limits<int64_t>::max()),
                    "seed of every random draw: sensor errors, noise, misplacement, random motion"),
       [](O& o, const V& v) { o.seed = static_cast<uint64_t>(v.i); },
       [](const O& o) { return std::to_string(o.seed); }},
      {opt::string("motion",
                   "hand motion, names joined with '+': still, calib_flat, calib_pinch, calib_rotate, eight_fixed, "
                   "eight_follow, index_flexion, index_abduction, grasp_rotation, random/natural"),
       [](O& o, const V& v) { o.motion = v.s; }, [](const O& o) { return o.motion; }},
      {with_default(opt::number("duration_s", "s", 0, 1e6, "length of still/random/grasp_rotation/calib_rotate"),
                    "the motion's own"),
       [](O& o, const V& v) { o.motion_params.duration_s = v.x; }, nullptr},
      {opt::boolean("repeat", "loop the motion"), [](O& o, const V& v) { o.repeat = v.b; },
       [](const O& o) { return show(o.repeat); }},
      {opt::number("heading_deg", "deg", -360, 360, "direction of the fingers at rest, counter-clockwise from east"),
       [](O& o, const V& v) { o.motion_params.heading_deg = v.x; },
       [](const O& o) { return show(o.motion_params.heading_deg); }},
      {opt::numbers("palm_position_m", "m", 3, "palm origin at rest in W"),
       [](O& o, const V& v) { o.motion_params.p_W_palm = v.vec3(); },
       [](const O& o) { return show(o.motion_params.p_W_palm); }},
      {opt::number("eight_length_m", "m", 0.01, 10, "Exp. 1 path length"),
       [](O& o, const V& v) { o.motion_params.eight_length_m = v.x; },
       [](const O& o) { return show(o.motion_params.eight_length_m); }},
      {opt::number("eight_follow_gain", "", -2, 2, "eight_follow: palm yaw per turn of the path tangent"),
       [](O& o, const V& v) { o.motion_params.eight_follow_gain = v.x; },
       [](const O& o) { return show(o.motion_params.eight_follow_gain); }},
      {opt::number("transition_s", "s", 0.01, 60, "smooth join between motions of a sequence"),
       [](O& o, const V& v) { o.motion_params.transition_s = v.x; },
       [](const O& o) { return show(o.motion_params.transition_s); }},
      {opt::number("rate_hz", "Hz", 1, 8000, "IMU sample and frame rate"), [](O& o, const V& v) { o.rate_Hz = v.x; },
       [](const O& o) { return show(o.rate_Hz); }},
      {opt::boolean("noise", "white noise and gyroscope bias random walk"), [](O& o, const V& v) { o.noise = v.b; },
       [](const O& o) { return show(o.noise); }},
      {opt::boolean("imperfections", "biases, scale and cross-axis errors, sensor misplacement"),
       [](O& o, const V& v) { o.imperfections = v.b; }, [](const O& o) { return show(o.imperfections); }},
      {opt::number("magnitude_uT", "µT", 0, 1000, "Earth field magnitude (default: Siena)"),
       [](O& o, const V& v) { o.room.earth.magnitude_uT = v.x; },
       [](const O& o) { return show(o.room.earth.magnitude_uT); }},
      {opt::number("inclination_deg", "deg", -90, 90, "Earth field inclination (dip), + down"),
       [](O& o, const V& v) { o.room.earth.inclination_deg = v.x; },
       [](const O& o) { return show(o.room.earth.inclination_deg); }},
      {opt::number("declination_deg", "deg", -180, 180, "Earth field declination, + east of north"),
       [](O& o, const V& v) { o.room.earth.declination_deg = v.x; },
       [](const O& o) { return show(o.room.earth.declination_deg); }},
      {opt::numbers("distortion_uT", "µT", 3, "uniform static room field added to Earth's, W"),
       [](O& o, const V& v) { o.room.offset_W_uT = v.vec3(); }, [](const O& o) { return show(o.room.offset_W_uT); }},
      {with_default(opt::numbers("world_dipole_position_m", "m", 3, "position of a fixed magnetic object in W"),
                    "none"),
       [](O& o, const V& v) {
         o.room.dipoles[0].p_W_m = v.vec3();
         o.room.dipole_count = 1;
       },
       nullptr},
      {with_default(opt::numbers("world_dipole_moment_Am2", "A·m²", 3, "moment of that object, W"), "none"),
       [](O& o, const V& v) {
         o.room.dipoles[0].m_W_Am2 = v.vec3();
         o.room.dipole_count = 1;
       },
       nullptr},
      {opt::string("devices",
                   "fingers carrying a device magnet: auto (the layout's on-device sensors), none, all, or e.g. "
                   "thumb,index"),
       [](O& o, const V& v) { o.devices = v.s; }, [](const O& o) { return o.devices; }},
      {opt::number("dipole_moment_Am2", "A·m²", 0, 1, "device magnet moment"),
       [](O& o, const V& v) { o.dipole_moment_Am2 = v.x; }, [](const O& o) { return show(o.dipole_moment_Am2); }},
      {opt::numbers("dipole_axis", "", 3, "moment direction in the carrying segment's frame"),
       [](O& o, const V& v) {
         o.dipole_axis_G = v.vec3();
         if (o.dipole_axis_G.norm() < 1e-9) throw InputError("sim glove option 'dipole_axis': zero vector");
       },
       [](const O& o) { return show(o.dipole_axis_G); }},
      {opt::numbers("dipole_offset_mm", "mm", 3, "magnet position from the sensor on the device, segment frame"),
       [](O& o, const V& v) { o.dipole_offset_from_sensor_m = v.vec3() * 1e-3; },
       [](const O& o) { return show(Vec3(o.dipole_offset_from_sensor_m * 1e3)); }},
      {opt::numbers("dipole_offset_distal_mm", "mm", 3,
                    "magnet position from the distal phalanx middle when no sensor rides the device"),
       [](O& o, const V& v) { o.dipole_offset_from_distal_m = v.vec3() * 1e-3; },
       [](const O& o) { return show(Vec3(o.dipole_offset_from_distal_m * 1e3)); }},
      {opt::number("motor_activity_gain", "", 0, 10, "moment × (1 + gain · motor activity)"),
       [](O& o, const V& v) { o.motor_activity_gain = v.x; }, [](const O& o) { return show(o.motor_activity_gain); }},
      {opt::number("misplacement_mm", "mm", 0, 50, "1σ sensor position error on its segment"),
       [](O& o, const V& v) { o.misplacement_mm = v.x; }, [](const O& o) { return show(o.misplacement_mm); }},
      {opt::number("misplacement_deg", "deg", 0, 45, "1σ sensor mounting rotation error"),
       [](O& o, const V& v) { o.misplacement_deg = v.x; }, [](const O& o) { return show(o.misplacement_deg); }},
      {opt::number("length_error", "", 0, 0.5, "1σ relative error of the true segment lengths vs the scene's hand"),
       [](O& o, const V& v) { o.length_error = v.x; }, [](const O& o) { return show(o.length_error); }},
      {opt::number("acc_range_g", "g", 2, 16, "MPU6050 accelerometer range: 2, 4, 8 or 16"),
       [](O& o, const V& v) { o.ranges.acc = table_entry<AccRange>("acc_range_g", v.x, kAccRanges_g, "2, 4, 8, 16"); },
       [](const O& o) { return show(kAccRanges_g[static_cast<size_t>(o.ranges.acc)]); }},
      {opt::number("gyro_range_dps", "°/s", 250, 2000, "MPU6050 gyroscope range: 250, 500, 1000 or 2000"),
       [](O& o, const V& v) {
         o.ranges.gyro = table_entry<GyroRange>("gyro_range_dps", v.x, kGyroRanges_dps, "250, 500, 1000, 2000");
       },
       [](const O& o) { return show(kGyroRanges_dps[static_cast<size_t>(o.ranges.gyro)]); }},
      {opt::number("mag_gain_Ga", "Ga", 0.88, 8.1, "HMC5883L range: 0.88, 1.3, 1.9, 2.5, 4.0, 4.7, 5.6 or 8.1"),
       [](O& o, const V& v) {
         o.ranges.mag =
             table_entry<MagGain>("mag_gain_Ga", v.x, kMagGains_Ga, "0.88, 1.3, 1.9, 2.5, 4.0, 4.7, 5.6, 8.1");
       },
       [](const O& o) { return show(kMagGains_Ga[static_cast<size_t>(o.ranges.mag)]); }},
      {opt::number("mag_rate_hz", "Hz", 0.75, 8000, "HMC5883L output rate"),
       [](O& o, const V& v) { o.mag.rate_Hz = v.x; }, [](const O& o) { return show(o.mag.rate_Hz); }},
      {opt::number("gyro_bias_dps", "°/s", 0, 100, "1σ gyroscope zero-rate offset per axis"),
       [](O& o, const V& v) { o.imu.gyr_bias_dps = v.x; }, [](const O& o) { return show(o.imu.gyr_bias_dps); }},
      {opt::number("gyro_noise_dps_rtHz", "°/s/√Hz", 0, 1, "gyroscope noise density"),
       [](O& o, const V& v) { o.imu.gyr_noise_dps_rtHz = v.x; },
       [](const O& o) { return show(o.imu.gyr_noise_dps_rtHz); }},
      {opt::number("gyro_bias_walk_dps_rtS", "°/s/√s", 0, 1, "gyroscope bias random walk"),
       [](O& o, const V& v) { o.imu.gyr_bias_walk_dps_rtS = v.x; },
       [](const O& o) { return show(o.imu.gyr_bias_walk_dps_rtS); }},
      {opt::number("acc_noise_ug_rtHz", "µg/√Hz", 0, 1e5, "accelerometer noise density"),
       [](O& o, const V& v) { o.imu.acc_noise_ug_rtHz = v.x; },
       [](const O& o) { return show(o.imu.acc_noise_ug_rtHz); }},
      {opt::number("mag_noise_uT", "µT", 0, 100, "magnetometer rms noise"),
       [](O& o, const V& v) { o.mag.noise_uT = v.x; }, [](const O& o) { return show(o.mag.noise_uT); }},
      {opt::number("mag_bias_uT", "µT", 0, 1000, "1σ magnetometer offset per axis"),
       [](O& o, const V& v) { o.mag.bias_uT = v.x; }, [](const O& o) { return show(o.mag.bias_uT); }},
      {opt::number("temperature_C", "°C", -40, 85, "MPU6050 temperature reported"),
       [](O& o, const V& v) { o.imu.temperature_C = v.x; }, [](const O& o) { return show(o.imu.temperature_C); }},
      {opt::number("imu_delay_s", "s", 0, 0.05,
                   "MPU6050 low-pass delay: each sample reads the motion this long before (firmware: 4.8 ms)"),
       [](O& o, const V& v) { o.imu.delay_s = v.x; }, [](const O& o) { return show(o.imu.delay_s); }},
      {opt::number("stencil_step_s", "s", 1e-5, 0.05, "finite-difference step of the kinematics"),
       [](O& o, const V& v) { o.stencil_step_s = v.x; }, [](const O& o) { return show(o.stencil_step_s); }},
  };
  return rows;
}

std::string strip(const std::string& s) {
  const auto b = s.find_first_not_of(" \t[");
  const auto e = s.find_last_not_of(" \t]");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

double to_double(const std::string& key, const std::string& v) {
  const std::string s = strip(v);
  char* end = nullptr;
  const double d = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(d))
    throw InputError("sim glove option '" + key + "': not a number: '" + v + "'");
  return d;
}

// An integer option's exact value (decimal; its range was checked on the double).
int64_t to_integer(const std::string& key, const std::string& v) {
  const std::string s = strip(v);
  char* end = nullptr;
  errno = 0;
  const long long i = std::strtoll(s.c_str(), &end, 10);
  if (errno == ERANGE) throw InputError("sim glove option '" + key + "': out of the 64-bit range: '" + v + "'");
  // "1e3" is an integer-valued double strtoll stops at: take the (exact, small) double then.
  if (end != s.c_str() + s.size()) return static_cast<int64_t>(to_double(key, v));
  return static_cast<int64_t>(i);
}

bool to_bool(const std::string& key, const std::string& v) {
  const std::string s = strip(v);
  if (s == "true" || s == "on" || s == "yes" || s == "1") return true;
  if (s == "false" || s == "off" || s == "no" || s == "0") return false;
  throw InputError("sim glove option '" + key + "': expected true/false: '" + v + "'");
}

std::vector<double> to_numbers(const std::string& key, const std::string& v) {
  std::stringstream ss(strip(v));
  std::string item;
  std::vector<double> out;
  while (std::getline(ss, item, ',')) out.push_back(to_double(key, item));
  return out;
}

std::string range_text(const OptionDecl& d) {
  if (d.lo == -kInf && d.hi == kInf) return "a number";
  return "in [" + show(d.lo) + ", " + show(d.hi) + "]";
}

// A value given as text, read as its declared type and checked against its declared range.
Value decode(const OptionDecl& d, const std::string& text) {
  Value v;
  const std::string& key = d.key;
  const auto in_range = [&](double x) {
    if (!(x >= d.lo && x <= d.hi))
      throw InputError("sim glove option '" + key + "': expected " + range_text(d) + ": '" + text + "'");
  };
  switch (d.type) {
    case OptionType::kBool:
      v.b = to_bool(key, text);
      break;
    case OptionType::kInteger:
      v.x = to_double(key, text);
      if (v.x != std::floor(v.x))
        throw InputError("sim glove option '" + key + "': expected an integer: '" + text + "'");
      in_range(v.x);
      v.i = to_integer(key, text);
      break;
    case OptionType::kNumber:
      v.x = to_double(key, text);
      in_range(v.x);
      break;
    case OptionType::kString:
      v.s = strip(text);
      break;
    case OptionType::kNumbers:
      v.v = to_numbers(key, text);
      if (d.count != 0 && v.v.size() != d.count)
        throw InputError("sim glove option '" + key + "': expected " + std::to_string(d.count) + " numbers x,y,z: '" +
                         text + "'");
      for (double x : v.v) in_range(x);
      break;
  }
  return v;
}

}  // namespace

const scene::DriverDecl& sim_glove_driver() {
  static const scene::DriverDecl decl = [] {
    scene::DriverDecl d;
    d.kind = "sim";
    d.doc = "simulated glove (drivers/glove/sim): exact ground truth, deterministic for a seed";
    const SimGloveOptions defaults;
    for (const OptionRow& r : option_rows()) {
      d.options.push_back(r.decl);
      if (r.show_default) d.options.back().default_value = r.show_default(defaults);
    }
    return d;
  }();
  return decl;
}

SimGloveOptions parse_sim_glove_options(const std::map<std::string, std::string>& kv) {
  SimGloveOptions o;
  const auto& rows = option_rows();
  for (const auto& [option, text] : kv) {
    const std::string& key = option;  // clang 14 cannot capture a structured binding in a lambda (C++20 P1091)
    const auto row = std::find_if(rows.begin(), rows.end(), [&](const OptionRow& r) { return r.decl.key == key; });
    if (row == rows.end()) throw InputError("sim glove: unknown option '" + key + "' (see engine/scene/README.md)");
    row->set(o, decode(row->decl, text));
  }
  return o;
}

}  // namespace hapticd::glove::sim
