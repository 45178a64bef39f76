// The calibration routine of a real glove, driven by the data: every frame goes in (add), and each
// step is found from the frames themselves (still detection, motion energy, the thumb–finger gap),
// never from a key press, so it runs the same live (`hapticd calibrate` over serial), from a recording
// (`--glove replay:FILE`) and on the simulated glove. All windows are in seconds of the glove's clock,
// so any frame rate from 50 Hz to 1 kHz works. The poses (engine/calibrate/README.md):
//   1  still      hand flat on a table, still                → gyroscope bias      (still_s)
//   2  turn       the flat, rigid hand turned slowly in figure-eights about every axis, then laid flat
//                 again                                     → magnetometer hard/soft iron (ellipsoid fit)
//                                                              and axis alignment, gyroscope scale (1b)
//   3  flat       flat and still again                      → zero pose (mounts)  (settle_s + zero_s)
//   4  pinches    the thumb tip on each finger tip in turn, slowly changing the posture → link lengths
// A step whose data do not qualify is repeated: a still window that moved starts again, a turn too
// short waits for more. finish() ends the pinches and fits the lengths.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "engine/calibrate/hand_calibrator.h"

namespace hapticd::calibrate {

struct RoutineParams {
  double block_s = 0.25;            // stillness is judged per block of this length
  double still_s = 1.0;             // step 1's window (gyroscope bias)
  double still_gyr_rad_s = 0.02;    // a block is still when each axis' std and its mean's change stay below
  double still_acc_m_s2 = 0.3;      //   these, for every sensor
  double turn_rad_s = 0.3;          // a block whose mean rate exceeds this on any sensor: the turn started
  double turn_min_s = 8.0;          // the turn counts once it lasted this long …
  double turn_end_still_s = 1.0;    //   … and the hand is still again for this long
  double settle_s = 1.0;            // step 3: the filters converge (still) before …
  double zero_s = 0.5;              //   … the zero-pose window (still)
  double pinch_gap_m = 0.015;       // a finger tip this close to the thumb tip (nominal model) is pinching
  double pinch_still_m = 0.0005;    // … and the two tips hold together: their offset is this close to its
  double pinch_still_tau_s = 0.1;   //   average over this time constant (relative speed below ~5 mm/s) …
  double pinch_settle_s = 0.3;      //   … for this long before the samples start (not while closing in)
  double pinch_sample_s = 0.02;     // one pinch sample per this interval
  double pinch_per_finger_s = 2.0;  // done() once every tracked finger has pinched this long
  bool turn = true;                 // step 2 (else the glove's magnetometer calibration is kept)
  bool fit_magnetometers = true;    // step 2 fits the magnetometers (else only the gyroscope scale)
};

enum class RoutineStep { kStill, kWaitTurn, kTurn, kSettle, kZero, kPinch, kDone };
const char* routine_step_name(RoutineStep s);

class CalibrationRoutine {
 public:
  CalibrationRoutine(HandCalibrator& cal, RoutineParams p = {});
  // One frame. Throws InputError when a step's fit is refused beyond repair (the reason says why).
  void add(const GloveFrame& frame);
  RoutineStep step() const { return step_; }
  // The pinch step has enough samples of every tracked finger.
  bool done() const;
  // Fits the link lengths from the pinches so far (after the pinch step began). Throws InputError
  // naming the step the data never reached.
  hand::LinkLengthResult finish();
  // Lines of what happened (steps found, fits, refusals), in order; the caller prints them.
  std::vector<std::string> take_messages();
  double pinch_seconds(Finger f) const { return pinch_s_[static_cast<size_t>(f)]; }
  double frame_rate_hz() const { return rate_hz_; }
  double t_s() const { return t_s_; }
  int gyro_scale_refused() const { return refused_; }

 private:
  void end_block();
  void start_step(RoutineStep s);
  void say(const std::string& line) { messages_.push_back(line); }

  HandCalibrator& cal_;
  RoutineParams p_;
  RoutineStep step_ = RoutineStep::kStill;
  std::vector<std::string> messages_;
  // the clock and the block statistics
  bool have_t_ = false;
  uint64_t t0_us_ = 0, last_us_ = 0;
  double t_s_ = 0.0, block_t0_s_ = 0.0, rate_hz_ = 0.0;
  long frames_ = 0;
  int block_n_ = 0;
  std::array<Vec3, kMaxSensors> gsum_{}, gsq_{}, asum_{}, asq_{};
  std::array<Vec3, kMaxSensors> run_gyr_{}, run_acc_{};  // first block's means of the current still run
  double run_s_ = 0.0;                                   // length of the current still run
  double step_t0_s_ = 0.0;                               // when the current step began
  // pinches
  std::array<double, kNumFingers> pinch_s_{};
  int pinch_finger_ = -1;                   // the finger being sampled, -1: none
  int pinch_candidate_ = -1;                // the finger nearest the thumb (within pinch_gap_m), maybe not yet held
  Vec3 pinch_offset_avg_P_ = Vec3::Zero();  // its tip − the thumb's tip, averaged (pinch_still_tau_s), m
  double pinch_held_s_ = 0.0;               // how long the two tips have held together
  int refused_ = 0;
  std::array<bool, kNumFingers> tracked_{};
};

}  // namespace hapticd::calibrate
