// The project's single-sensor IMU log: CSV (optionally gzip-compressed), one header line, the columns of
// the BROAD conversion (data/broad/README.md). Format, as documented in engine/fusion/README.md:
//   required  t (s, strictly increasing), gyr_x..z (rad/s), acc_x..z (m/s²)
//   optional  mag_x..z (µT; all three empty on a row = no magnetometer sample on that tick),
//             ref_qw, ref_qx, ref_qy, ref_qz (reference q_WS; all empty = no reference on that row),
//             movement (0/1; rows with 0 do not count in the metric; absent = every row counts)
// Column order is free; unknown columns are ignored.
#pragma once

#include <string>
#include <vector>

#include "engine/core/math.h"

namespace hapticd::fusion {

struct ImuLog {
  std::vector<double> t_s;
  std::vector<Vec3> gyr_rad_s, acc_m_s2, mag_uT;
  std::vector<char> has_mag;
  std::vector<Quat> ref_q_WS;
  std::vector<char> has_ref;
  std::vector<char> movement;
  bool has_mag_column = false;
  bool has_ref_column = false;
  std::size_t size() const { return t_s.size(); }
};

// Throws InputError naming file:line for a missing column, a non-numeric/NaN/Inf cell, an empty or too
// short log (fewer than 2 rows) and a non-increasing time.
ImuLog read_imu_log(const std::string& path);

}  // namespace hapticd::fusion
