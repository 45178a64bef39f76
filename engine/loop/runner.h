// The runner: the clock and the driver I/O around the tick, on the calling thread, with either clock
// (a two-hand run may give the second hand's read and sense half, and its proxies, to a worker thread:
// hand_worker.h).
//   begin tick (tick, t_s, commands) ► read glove ► step_sense ► step_act (step.h) ► write devices ►
//   timing + watchdog ► snapshot (every TickSink: recorder, DDS publisher)
// Nothing in a tick allocates, locks, does I/O or throws (drivers and sinks promise the same).
#pragma once

#include <array>
#include <csignal>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/device_driver.h"
#include "engine/core/glove_driver.h"
#include "engine/loop/clock.h"
#include "engine/loop/command.h"
#include "engine/loop/data.h"
#include "engine/loop/model.h"
#include "engine/loop/realtime.h"
#include "engine/loop/stages.h"
#include "engine/loop/timing.h"

namespace hapticd::loop {

class HandWorker;

// Receives the state at the end of every tick ("snapshot"). Must not block: copy what you need into
// a preallocated lock-free buffer and let another thread do the work.
class TickSink {
 public:
  virtual ~TickSink() = default;
  virtual void on_tick(const Model& m, const Data& d) noexcept = 0;
};

struct Drivers {
  glove::GloveDriver* glove = nullptr;         // none: read glove is skipped
  std::vector<device::DeviceDriver*> devices;  // none: write devices is skipped
};

enum class StopReason { kCompleted, kSignal };

// One hand of a run (data.h "hands"): its Model and Data, its drivers, and the sinks that get its state at
// the end of every tick. A scene's hands run in one loop, on one clock, under one watchdog.
struct HandRun {
  const Model* model = nullptr;
  Data* data = nullptr;
  const Drivers* drivers = nullptr;  // null: none (outlives the run)
  std::span<TickSink* const> sinks;
};

// The clock is the Model's (m.loop.clock).
struct RunOptions {
  std::uint64_t ticks = 0;                           // 0: the Model's run (m.ticks; 0 there: until stopped)
  const volatile std::sig_atomic_t* stop = nullptr;  // nonzero: stop after the current tick
  CommandQueue* commands = nullptr;                  // client commands (may be null)
  // Called between ticks every progress_every ticks (offline progress display); may be empty.
  std::function<void(std::uint64_t done, std::uint64_t total)> progress;
  std::uint64_t progress_every = 1000;
  TickClock* clock = nullptr;  // the real-time clock's time source; null: CLOCK_MONOTONIC (tests pass a fake)
  // Per-stage wall times (Data::timing.stages, RunResult::stage_us...): two CLOCK_MONOTONIC reads per part,
  // 15 parts, well under 1 µs a tick (`hapticd bench tick` prints the figure as timing_hook_us).
  bool stage_timing = true;
  // Two-hand runs: the second hand's glove read and sense half, and its proxies_and_force_law, run on a
  // HandWorker thread beside the first's (hand_worker.h). Same results, one core kept busy spinning for the run. The
  // callers turn it on for offline runs on a machine with two or more CPUs (parallel_hands_by_default).
  bool parallel_hands = false;
};

// The CPUs this process may run on (its affinity mask: taskset and a container's cpuset count, unlike
// std::thread::hardware_concurrency); at least 1.
int usable_cpus() noexcept;

// The default of RunOptions::parallel_hands for a run with this clock: offline, with ≥ 2 usable CPUs.
// Not in real time: a two-hand tick is far inside the period there, and the spinning worker would take the
// core the recorder's writer and DDS need.
bool parallel_hands_by_default(ClockKind clock);

struct RunResult {
  std::uint64_t ticks = 0;   // ticks run
  double sim_time_s = 0.0;   // ticks · dt
  double wall_time_s = 0.0;  // from the first tick's start to the last tick's end
  StopReason reason = StopReason::kCompleted;
  int signal = 0;          // the signal number when reason == kSignal
  TimingSummary duration;  // tick duration (compute), µs
  TimingSummary lateness;  // tick start vs schedule (real-time), µs
  // per-stage wall times (RunOptions::stage_timing; all zero when off), µs
  bool stage_timing = false;
  std::array<TimingSummary, kNumTimedStages> stage_us{};  // pipeline order (Pipeline::sense, then act)
  TimingSummary read_glove_us, write_devices_us, snapshot_us;
  std::uint64_t deadline_misses = 0;
  std::uint64_t longest_miss_streak = 0;
  std::uint64_t skipped_periods = 0;  // real-time periods dropped to catch up after overruns
  // RunOptions::parallel_hands on a two-hand run: the second hand's jobs (two a tick: its read and sense
  // half, its proxies_and_force_law) that ran on the worker, and those the loop thread ran itself because
  // the worker had not started them yet
  bool parallel_hands = false;
  std::uint64_t worker_jobs = 0, worker_jobs_taken_back = 0;
  // watchdog (watchdog.h): trips, recoveries, and whether it latched
  bool watchdog_tripped = false;    // it tripped at least once
  std::uint64_t watchdog_tick = 0;  // the first trip's tick
  int watchdog_limit = 0;
  WatchdogParams watchdog;                                     // the settings it ran with
  std::uint64_t watchdog_trips = 0;                            // every trip (the latching one included)
  std::array<std::uint64_t, kMaxWatchdogEvents> trip_ticks{};  // the first min(trips, 16) trips' ticks
  std::uint64_t watchdog_recoveries = 0;                       // times the devices resumed (ramp started) after a trip
  std::array<std::uint64_t, kMaxWatchdogEvents> recovered_ticks{};  // the first min(recoveries, 16)
  bool watchdog_latched = false;             // the devices stayed neutral to the end (policy latch or max_trips)
  std::uint64_t watchdog_neutral_ticks = 0;  // ticks the watchdog held the devices neutral
  RealtimeStatus realtime;                   // the loop thread's real-time options: what was obtained
  // the drivers' health at the end of the run (counters since start; Data::glove_health, device_health)
  bool has_glove = false;
  glove::GloveHealth glove_health;
  int device_drivers = 0;                 // 0: no devices
  device::DeviceHealth device_health;     // summed over the device drivers
  std::uint64_t tracking_lost_ticks = 0;  // ticks with the glove's tracking lost (devices held neutral)
  std::uint64_t device_fault_ticks = 0;   // ticks with a device driver disconnected (devices held neutral)
  std::uint64_t nonfinite_ticks = 0;      // ticks with a NaN/Inf in the tick's state (devices held neutral)
  std::uint64_t nonfinite_tick = 0;       // the first of them
  std::string_view nonfinite_stage;       // its stage ("": none) and quantity (static strings)
  const char* nonfinite_what = "";
  bool devices_neutral = false;
  std::uint64_t neutral_tick = 0;
  std::string neutral_reason;  // why the devices were put to neutral (empty: they were not)
};

class Runner {
 public:
  // Preallocates the timing histograms; the Model must outlive the Runner.
  explicit Runner(const Model& m);
  ~Runner();
  Runner(const Runner&) = delete;
  Runner& operator=(const Runner&) = delete;
  RunResult run(Data& d, const Pipeline& p, const Drivers& drivers, std::span<TickSink* const> sinks,
                const RunOptions& options);
  // Every hand of a scene (1 or 2; the first's Model is the one the Runner was made with). Per tick: the
  // commands are taken once and seen by every hand; each hand reads its glove and runs step_sense; step_act
  // runs over the hands together (step.h); each writes its devices; the watchdog's neutral holds them all.
  // The RunResult's per-hand fields are summed (counts) or the first hand's (health, first non-finite).
  // With options.parallel_hands, the second hand's read and step_sense, and its proxies, run on the
  // Runner's HandWorker (made at the first such run, kept for the next ones).
  RunResult run(std::span<const HandRun> hands, const Pipeline& p, const RunOptions& options);

 private:
  const Model& m_;
  TimingHistogram duration_us_;
  TimingHistogram lateness_us_;
  std::vector<TimingHistogram> parts_us_;  // kNumTimedStages stages, then read glove, write devices, snapshot
  std::unique_ptr<HandWorker> worker_;     // parallel two-hand runs
};

}  // namespace hapticd::loop
