#include "engine/loop/runner.h"

#include <sched.h>

#include <algorithm>
#include <memory>
#include <thread>

#include "engine/core/monotonic_clock.h"
#include "engine/loop/clock.h"
#include "engine/loop/hand_worker.h"
#include "engine/loop/step.h"
#include "engine/loop/watchdog.h"

namespace hapticd::loop {

namespace {

void begin_tick(const Model& m, Data& d, std::uint64_t tick, CommandQueue* queue) noexcept {
  d.tick = tick;
  d.t_s = static_cast<double>(tick) / m.loop.rate_hz;
  d.command_count = 0;
  if (queue != nullptr) {
    while (d.command_count < kMaxCommandsPerTick &&
           queue->try_pop(d.commands[static_cast<std::size_t>(d.command_count)])) {
      ++d.command_count;
    }
    d.commands_total += static_cast<std::uint64_t>(d.command_count);
  }
}

void read_glove(const Drivers& drv, Data& d) noexcept {
  d.glove_frame_count = 0;
  if (drv.glove == nullptr) return;
  const int n = drv.glove->read(d.glove_frames.data(), kMaxGloveFramesPerTick);
  d.glove_frame_count = std::clamp(n, 0, kMaxGloveFramesPerTick);
  d.glove_frames_total += static_cast<std::uint64_t>(d.glove_frame_count);
  d.glove_health = drv.glove->health();
  d.tracking_lost = d.glove_health.tracking_lost;
}

// `add` into `sum` (counters summed; connected and at_neutral only while every driver is)
void add_device_health(device::DeviceHealth& sum, const device::DeviceHealth& add, bool first) noexcept {
  if (first) sum = {};
  sum.connected = first ? add.connected : sum.connected && add.connected;
  sum.at_neutral = first ? add.at_neutral : sum.at_neutral && add.at_neutral;
  sum.commands_sent += add.commands_sent;
  sum.write_errors += add.write_errors;
  sum.commands_dropped += add.commands_dropped;
  sum.reconnects += add.reconnects;
  sum.acks += add.acks;
  sum.ack_timeouts += add.ack_timeouts;
  sum.rx_corrupt += add.rx_corrupt;
  sum.board_watchdog_trips += add.board_watchdog_trips;
}

// The device drivers' health counters, summed (one serial board drives every device); not connected
// without a driver.
device::DeviceHealth device_health_sum(const Drivers& drv) noexcept {
  device::DeviceHealth sum;
  sum.connected = false;
  for (std::size_t i = 0; i < drv.devices.size(); ++i) add_device_health(sum, drv.devices[i]->health(), i == 0);
  return sum;
}

// A device driver that reports itself disconnected is a fault: every device neutral while it lasts
// (a serial board that comes back resumes; its driver sends neutral first on reconnect).
void check_devices(const Drivers& drv, Data& d) noexcept {
  d.device_health = device_health_sum(drv);
  d.safety.driver_fault = !drv.devices.empty() && !d.device_health.connected;
}

// The watchdog tripped: neutral at once (this tick's command is already out), held by the safety stage
// until it recovers.
void watchdog_hold(const Drivers& drv, Data& d) noexcept {
  SafetyData& s = d.safety;
  s.watchdog_hold = true;
  s.force_scale = 0.0;
  for (device::DeviceDriver* dev : drv.devices) dev->neutral();
  s.at_neutral = true;
}

// Latches neutral for the rest of the run (watchdog, shutdown) and sends it at once; the next tick's
// safety stage keeps every command neutral.
void latch_neutral(const Drivers& drv, Data& d, const char* why, std::uint32_t faults) noexcept {
  SafetyData& s = d.safety;
  if (s.latched) return;
  s.latched = true;
  s.latched_faults = faults;
  s.latched_reason = why;
  s.latched_tick = d.tick;
  for (device::DeviceDriver* dev : drv.devices) dev->neutral();
  s.at_neutral = true;
}

// Neutral while the safety stage holds it (latched, tracking lost, driver fault); else the command.
void write_devices(const Drivers& drv, Data& d) noexcept {
  SafetyData& s = d.safety;
  if (s.hold_neutral) {
    if (!s.at_neutral) {
      for (device::DeviceDriver* dev : drv.devices) dev->neutral();
      s.at_neutral = true;
    }
    return;
  }
  if (!d.servo_valid) return;
  for (device::DeviceDriver* dev : drv.devices) dev->write(d.servo);
  s.at_neutral = false;
}

// The other hands see the first hand's tick and commands (each applies what is addressed to it: a wrist
// pose to its hand; object commands are the first hand's stage's to apply). Only the first hand's copy
// owns a command's mesh.
void share_tick(const Data& first, Data& other) noexcept {
  other.tick = first.tick;
  other.t_s = first.t_s;
  other.command_count = first.command_count;
  other.commands_total = first.commands_total;
  for (int i = 0; i < first.command_count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    other.commands[k] = first.commands[k];
    other.commands[k].mesh = nullptr;
  }
}

constexpr double ns_to_us(std::int64_t ns) { return static_cast<double>(ns) * 1e-3; }

// parts_us_ beyond the pipeline's stages
constexpr std::size_t kPartReadGlove = kNumTimedStages, kPartWriteDevices = kNumTimedStages + 1,
                      kPartSnapshot = kNumTimedStages + 2, kNumParts = kNumTimedStages + 3;

const Drivers kNoDrivers{};  // a hand without drivers

// a part's time summed over the hands of this tick, µs
double stage_sum(const std::array<Data*, kMaxHands>& ds, std::size_t n, std::size_t stage) noexcept {
  double us = 0.0;
  for (std::size_t h = 0; h < n; ++h) us += ds[h]->timing.stages.stage_us[stage];
  return us;
}
double part_sum(const std::array<Data*, kMaxHands>& ds, std::size_t n, double StageTimes::*part) noexcept {
  double us = 0.0;
  for (std::size_t h = 0; h < n; ++h) us += ds[h]->timing.stages.*part;
  return us;
}

// µs since t0_ns on the monotonic clock
double us_since(std::uint64_t t0_ns) noexcept { return static_cast<double>(monotonic_ns() - t0_ns) * 1e-3; }

// Runs part(); with stage timing on, stores its time in us_out (µs). Off, no clock is read.
template <class Part>
void run_timed(bool timing, double& us_out, Part&& part) {
  if (!timing) {
    part();
    return;
  }
  const std::uint64_t t0 = monotonic_ns();
  part();
  us_out = us_since(t0);
}

}  // namespace

// stage histograms: 0.1 µs bins up to 2 ms (a stage beyond that lands in the overflow bin; max stays exact)
Runner::Runner(const Model& m)
    : m_(m),
      duration_us_(0.1, 20000.0),
      lateness_us_(0.1, 20000.0),
      parts_us_(kNumParts, TimingHistogram(0.1, 2000.0)) {}

Runner::~Runner() = default;

RunResult Runner::run(Data& d, const Pipeline& p, const Drivers& drivers, std::span<TickSink* const> sinks,
                      const RunOptions& o) {
  const HandRun hand{&m_, &d, &drivers, sinks};
  return run(std::span<const HandRun>(&hand, 1), p, o);
}

namespace {
// One hand's glove read and sense half: on the loop thread, or for the second hand of a parallel
// two-hand run on the HandWorker (whose job context this is).
struct SenseHalf {
  const Pipeline* pipeline = nullptr;
  const Model* model = nullptr;
  Data* data = nullptr;
  const Drivers* drivers = nullptr;
  bool timed = false;

  void run() const noexcept {
    Data& dh = *data;
    run_timed(timed, dh.timing.stages.read_glove_us, [&] { read_glove(*drivers, dh); });
    check_devices(*drivers, dh);
    step_sense(*pipeline, *model, dh);
  }
  static void job(void* self) noexcept { static_cast<const SenseHalf*>(self)->run(); }
};

}  // namespace

int usable_cpus() noexcept {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

bool parallel_hands_by_default(ClockKind clock) { return clock == ClockKind::kOffline && usable_cpus() >= 2; }

RunResult Runner::run(std::span<const HandRun> hands, const Pipeline& p, const RunOptions& o) {
  const bool realtime = m_.loop.clock == ClockKind::kRealtime;
  MonotonicClock monotonic;
  TickClock& clock = o.clock != nullptr ? *o.clock : monotonic;
  // 0 ticks (duration 0): until stopped
  const std::uint64_t total = o.ticks != 0 ? o.ticks : m_.ticks != 0 ? m_.ticks : UINT64_MAX;
  const std::uint64_t period_ns = m_.period_ns;
  const auto spin_ns = static_cast<std::uint64_t>(std::max(0.0, m_.loop.spin_us) * 1e3);
  const std::size_t n = std::min<std::size_t>(hands.size(), kMaxHands);
  std::array<const Model*, kMaxHands> models{};
  std::array<Data*, kMaxHands> datas{};
  std::array<const Drivers*, kMaxHands> drvs{};
  for (std::size_t h = 0; h < n; ++h) {
    models[h] = hands[h].model;
    datas[h] = hands[h].data;
    drvs[h] = hands[h].drivers != nullptr ? hands[h].drivers : &kNoDrivers;
  }
  Data& d = *datas[0];  // the first hand: the commands, the tick's figures, the run's result
  duration_us_.reset();
  lateness_us_.reset();
  for (TimingHistogram& hist : parts_us_) hist.reset();
  for (std::size_t h = 0; h < n; ++h) {
    StageTimes& sth = datas[h]->timing.stages;
    sth = StageTimes{};
    sth.enabled = o.stage_timing;
  }
  const StageTimes& st = d.timing.stages;
  Watchdog watchdog(watchdog_params(m_.loop), m_.loop.rate_hz);
  RunResult r;
  std::array<SenseHalf, kMaxHands> halves{};
  for (std::size_t h = 0; h < n; ++h) halves[h] = {&p, models[h], datas[h], drvs[h], st.enabled};
  // the worker exists before the loop thread's real-time options are applied here: it keeps the normal
  // scheduling policy
  HandWorker* worker = nullptr;
  if (o.parallel_hands && n == 2) {
    if (!worker_) worker_ = std::make_unique<HandWorker>();  // once per Runner: later runs allocate nothing
    worker = worker_.get();
    worker->begin_run();
  }
  // however the run ends (a progress callback may throw), the worker goes back to sleep, not spinning
  struct EndRunOnExit {
    HandWorker* worker;
    ~EndRunOnExit() {
      if (worker != nullptr) worker->end_run();
    }
  } const end_run_on_exit{worker};
  const std::uint64_t on_worker_before = worker != nullptr ? worker->jobs_on_worker() : 0;
  const std::uint64_t taken_back_before = worker != nullptr ? worker->jobs_taken_back() : 0;

  // real-time options on this (the loop) thread, after every other thread of the run exists (threads
  // inherit the scheduling policy)
  if (realtime) {
    r.realtime = apply_realtime(m_.loop.realtime);
  } else if (m_.loop.realtime.any()) {
    r.realtime.requested = true;
    r.realtime.text = "not applied (offline clock)";
  } else {
    r.realtime.text = "off";
  }
  for (std::size_t h = 0; h < n; ++h) {
    datas[h]->safety.force_scale = 1.0;
    datas[h]->safety.watchdog_hold = false;
  }

  const std::uint64_t t0 = clock.now_ns();
  std::uint64_t slot = 0;  // real-time: index of the period this tick is scheduled in
  std::uint64_t t_end = t0;
  std::uint64_t tick = 0;
  for (; tick < total; ++tick) {
    std::uint64_t scheduled = t0;
    if (realtime) {
      scheduled = t0 + slot * period_ns;
      clock.wait_until_ns(scheduled, spin_ns);
    }
    const std::uint64_t t_start = clock.now_ns();

    begin_tick(m_, d, tick, o.commands);
    for (std::size_t h = 1; h < n; ++h) share_tick(d, *datas[h]);
    bool tracking_lost = false, driver_fault = false;
    if (worker) {
      worker->offer(&SenseHalf::job, &halves[1]);
      halves[0].run();
      worker->finish();
    } else {
      for (std::size_t h = 0; h < n; ++h) halves[h].run();
    }
    step_act(p, std::span<const Model* const>(models.data(), n), std::span<Data* const>(datas.data(), n), worker);
    for (std::size_t h = 0; h < n; ++h) {
      Data& dh = *datas[h];
      run_timed(st.enabled, dh.timing.stages.write_devices_us, [&] { write_devices(*drvs[h], dh); });
      tracking_lost = tracking_lost || dh.tracking_lost;
      driver_fault = driver_fault || dh.safety.driver_fault;
    }
    if (tracking_lost) ++r.tracking_lost_ticks;
    if (driver_fault) ++r.device_fault_ticks;
    t_end = clock.now_ns();

    // timing and watchdog (one clock, one watchdog: every hand's devices follow it)
    d.timing.duration_us = ns_to_us(static_cast<std::int64_t>(t_end - t_start));
    d.timing.lateness_us = realtime ? ns_to_us(static_cast<std::int64_t>(t_start - scheduled)) : 0.0;
    d.timing.deadline_miss = realtime && t_end > scheduled + period_ns;
    duration_us_.add(d.timing.duration_us);
    if (realtime) lateness_us_.add(d.timing.lateness_us);
    if (d.safety.watchdog_hold) ++r.watchdog_neutral_ticks;
    const Watchdog::Event event = watchdog.update(d.timing.deadline_miss, tick);
    for (std::size_t h = 0; h < n; ++h) {
      Data& dh = *datas[h];
      switch (event) {
        case Watchdog::Event::kTripped:
          watchdog_hold(*drvs[h], dh);
          break;
        case Watchdog::Event::kLatched:
          dh.safety.watchdog_hold = true;  // latch_neutral sends the neutral
          latch_neutral(*drvs[h], dh, "watchdog: consecutive real-time deadline misses", device::kFaultDeadlineMiss);
          break;
        case Watchdog::Event::kRecovered:
          dh.safety.watchdog_hold = false;
          break;
        case Watchdog::Event::kNone:
          break;
      }
      dh.safety.force_scale = watchdog.force_scale();
      dh.consecutive_misses = watchdog.consecutive();
      if (h != 0) {
        dh.timing.duration_us = d.timing.duration_us;
        dh.timing.lateness_us = d.timing.lateness_us;
        dh.timing.deadline_miss = d.timing.deadline_miss;
      }
    }

    // snapshot (its time reaches the sinks one tick later: StageTimes::snapshot_us). A part's time is
    // every hand's summed: what the part costs the tick.
    if (st.enabled) {
      for (std::size_t i = 0; i < kNumTimedStages; ++i) parts_us_[i].add(stage_sum(datas, n, i));
      parts_us_[kPartReadGlove].add(part_sum(datas, n, &StageTimes::read_glove_us));
      parts_us_[kPartWriteDevices].add(part_sum(datas, n, &StageTimes::write_devices_us));
    }
    double snapshot_us = 0.0;
    for (std::size_t h = 0; h < n; ++h) {
      Data& dh = *datas[h];
      run_timed(st.enabled, dh.timing.stages.snapshot_us, [&] {
        for (TickSink* s : hands[h].sinks) s->on_tick(*models[h], dh);
      });
      snapshot_us += dh.timing.stages.snapshot_us;
    }
    if (st.enabled) parts_us_[kPartSnapshot].add(snapshot_us);

    if (realtime) {
      ++slot;
      // After an overrun, start the next tick in the next whole period instead of bursting to catch up.
      const std::uint64_t now = clock.now_ns();
      const std::uint64_t next_free = (now - t0) / period_ns + 1;
      if (t0 + slot * period_ns < now && next_free > slot) {
        r.skipped_periods += next_free - slot;
        slot = next_free;
      }
    }
    if (o.stop != nullptr && *o.stop != 0) {
      r.reason = StopReason::kSignal;
      r.signal = static_cast<int>(*o.stop);
      ++tick;
      break;
    }
    if (o.progress && o.progress_every != 0 && (tick + 1) % o.progress_every == 0) o.progress(tick + 1, total);
  }

  if (r.reason == StopReason::kSignal) {
    for (std::size_t h = 0; h < n; ++h)
      latch_neutral(*drvs[h], *datas[h], "shutdown: stop requested by signal", device::kFaultShutdown);
  }

  r.ticks = tick;
  r.sim_time_s = static_cast<double>(tick) / m_.loop.rate_hz;
  r.wall_time_s = static_cast<double>(t_end - t0) * 1e-9;
  r.duration = duration_us_.summary();
  r.lateness = lateness_us_.summary();
  r.stage_timing = st.enabled;
  if (st.enabled) {
    for (std::size_t i = 0; i < kNumTimedStages; ++i) r.stage_us[i] = parts_us_[i].summary();
    r.read_glove_us = parts_us_[kPartReadGlove].summary();
    r.write_devices_us = parts_us_[kPartWriteDevices].summary();
    r.snapshot_us = parts_us_[kPartSnapshot].summary();
  }
  r.deadline_misses = watchdog.misses();
  r.longest_miss_streak = watchdog.longest_streak();
  r.watchdog = watchdog_params(m_.loop);
  r.watchdog_trips = watchdog.trips();
  r.watchdog_tripped = r.watchdog_trips > 0;
  r.watchdog_tick = watchdog.trip_ticks()[0];
  r.watchdog_limit = static_cast<int>(watchdog.limit());
  // the first hand with a non-finite value (the hands' ticks with one summed)
  for (std::size_t h = n; h-- > 0;) {
    const SafetyData& sh = datas[h]->safety;
    r.nonfinite_ticks += sh.nonfinite_ticks;
    if (sh.nonfinite_ticks == 0) continue;
    r.nonfinite_tick = sh.first_nonfinite_tick;
    r.nonfinite_stage = sh.first_nonfinite_stage;
    r.nonfinite_what = sh.first_nonfinite_what;
  }
  r.trip_ticks = watchdog.trip_ticks();
  r.watchdog_recoveries = watchdog.recoveries();
  r.recovered_ticks = watchdog.recover_ticks();
  r.watchdog_latched = watchdog.latched();
  if (r.realtime.fifo) leave_realtime();
  // the counters as they stand after the last tick's writes (the glove's: the first hand's)
  const Drivers& drivers = *drvs[0];
  r.has_glove = drivers.glove != nullptr;
  if (r.has_glove) r.glove_health = drivers.glove->health();
  r.device_health = device_health_sum(drivers);  // without any device driver: not connected
  for (std::size_t h = 0; h < n; ++h) {
    if (drvs[h]->devices.empty()) continue;
    add_device_health(r.device_health, device_health_sum(*drvs[h]), r.device_drivers == 0);
    r.device_drivers += static_cast<int>(drvs[h]->devices.size());
  }
  r.devices_neutral = d.safety.latched;
  r.neutral_tick = d.safety.latched_tick;
  if (d.safety.latched_reason != nullptr) r.neutral_reason = d.safety.latched_reason;
  if (worker != nullptr) {
    r.parallel_hands = true;
    r.worker_jobs = worker->jobs_on_worker() - on_worker_before;
    r.worker_jobs_taken_back = worker->jobs_taken_back() - taken_back_before;
  }
  return r;
}

}  // namespace hapticd::loop
