#include "engine/loop/columns.h"

#include "engine/loop/data.h"
#include "engine/loop/model.h"

namespace hapticd::loop {

namespace {

// ---- loop
double col_tick(const Data& d, int) { return static_cast<double>(d.tick); }
double col_t(const Data& d, int) { return d.t_s; }
double col_commands(const Data& d, int) { return d.command_count; }
double col_glove_frames(const Data& d, int) { return d.glove_frame_count; }
double col_neutral(const Data& d, int) { return d.devices_neutral ? 1.0 : 0.0; }
// ---- timing (wall clock)
double col_duration(const Data& d, int) { return d.timing.duration_us; }
double col_lateness(const Data& d, int) { return d.timing.lateness_us; }
double col_miss(const Data& d, int) { return d.timing.deadline_miss ? 1.0 : 0.0; }

void add(ColumnRegistry& r, const char* name, const char* unit, const char* what, ColumnGetter get, int arg = 0,
         ColumnClock clock = ColumnClock::kSim) {
  r.push_back(Column{name, unit, what, get, arg, clock});
}

}  // namespace

ColumnRegistry build_columns(const Model&) {
  ColumnRegistry r;
  // Both logs start with tick and t_s, so either can be plotted against time on its own.
  add(r, "tick", "", "tick index, 0-based", &col_tick);
  add(r, "t_s", "s", "simulated time of the tick", &col_t);
  add(r, "commands", "", "client commands taken this tick", &col_commands);
  add(r, "glove_frames", "", "glove frames read this tick", &col_glove_frames);
  add(r, "devices_neutral", "", "1 while the devices are held at neutral", &col_neutral);

  add(r, "tick", "", "tick index, 0-based", &col_tick, 0, ColumnClock::kWall);
  add(r, "t_s", "s", "simulated time of the tick", &col_t, 0, ColumnClock::kWall);
  add(r, "tick_duration_us", "us", "wall time from tick start to the end of write devices", &col_duration, 0,
      ColumnClock::kWall);
  add(r, "lateness_us", "us", "tick start minus its scheduled start (real-time clock)", &col_lateness, 0,
      ColumnClock::kWall);
  add(r, "deadline_miss", "", "1 when the tick ended after its period (real-time clock)", &col_miss, 0,
      ColumnClock::kWall);

  // ---- each stage adds its columns here, in pipeline order (calibrate, fuse, hand, contact, force, device)
  return r;
}

}  // namespace hapticd::loop
