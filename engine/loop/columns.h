// The column registry: what the run recorder logs every tick. Built once at compile from the Model
// (so per-sensor and per-finger columns follow the scene), evaluated on the real-time thread by
// plain function calls (no allocation). Each stage adds its own columns in columns.cpp.
#pragma once

#include <string>
#include <vector>

namespace hapticd::loop {

struct Data;

// kSim columns depend only on the scene, the inputs and the seed: offline runs reproduce them bit for
// bit (ticks.bin). kWall columns measure the machine (tick duration, lateness): timing.bin.
enum class ColumnClock { kSim, kWall };

// Reads one value from Data; `arg` selects an element (sensor, finger, axis...) so one getter serves many.
using ColumnGetter = double (*)(const Data& d, int arg);

struct Column {
  std::string name;         // unique, snake_case, ends with its unit where it has one: "t_s", "f_F_index_z_N"
  std::string unit;         // SI symbol as plotted ("s", "N", "rad", "us"); "" for counts and flags
  std::string description;  // one line, for the log header and README
  ColumnGetter get = nullptr;
  int arg = 0;
  ColumnClock clock = ColumnClock::kSim;
};

using ColumnRegistry = std::vector<Column>;

struct Model;
// Every stage's columns in pipeline order; called by compile().
ColumnRegistry build_columns(const Model& m);

}  // namespace hapticd::loop
