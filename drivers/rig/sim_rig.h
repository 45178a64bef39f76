// The simulated rig: the simulated glove and the simulated fingertip devices of one run, owned together
// and linked explicitly. After every step of the devices (write), each device's motor activity (its
// fastest servo, 0…1) scales the magnetic dipole the glove simulates on that finger
// (SimGlove::set_motor_activity), so the servo motors' field disturbs the glove's magnetometers as the
// servos run, as on the real rig. The loop sees the parts through the drivers add_glove()/add_devices()
// return: thin forwarders a recorder may wrap (--record: RecordingGlove) without breaking the link.
// Ground truth (--record with the simulated glove): after every read of the glove (one per loop tick) the
// rig writes the truth of the glove's newest sample as one row (drivers/glove/sim/truth_row.h) into a
// RowSink, the run recorder's truth log: a preallocated lock-free ring, no I/O on the loop thread.
#pragma once

#include <memory>

#include "drivers/device/sim/sim_device.h"
#include "drivers/glove/sim/sim_glove.h"
#include "drivers/glove/sim/truth_row.h"
#include "engine/core/device_driver.h"
#include "engine/core/glove_driver.h"
#include "engine/core/row_sink.h"

namespace hapticd::rig {

class SimRig {
 public:
  SimRig() = default;
  SimRig(const SimRig&) = delete;
  SimRig& operator=(const SimRig&) = delete;

  // Takes a part and returns the driver the loop uses for it; the rig must outlive that driver.
  // Off the real-time path.
  std::unique_ptr<glove::GloveDriver> add_glove(std::unique_ptr<glove::sim::SimGlove> glove);
  std::unique_ptr<device::DeviceDriver> add_devices(std::unique_ptr<device::SimDevice> devices);

  glove::sim::SimGlove* glove() const noexcept { return glove_.get(); }   // null until added
  device::SimDevice* devices() const noexcept { return devices_.get(); }  // null until added

  // The devices' motor activity → the glove's dipoles (nothing unless both parts are there). The devices'
  // driver calls it after every write() and neutral(), i.e. before the glove's next read. Real-time safe.
  void link_motors() noexcept;

  // The columns of the glove's truth rows (the glove must be added), for the recorder's truth log.
  std::vector<glove::sim::TruthColumn> truth_columns() const;
  // From the next read of the glove on, one truth row per read into sink (nullptr: none), for a loop at
  // loop_rate_hz (the row's t_s). sink->width() must be truth_columns().size(); throws InputError when the
  // glove is missing or the width differs. Off the real-time path, before the run.
  void record_truth(RowSink* sink, double loop_rate_hz);
  // The glove's driver calls it after every read: that read's truth row. Real-time safe.
  void on_glove_read() noexcept;
  void on_glove_start() noexcept { truth_reads_ = 0; }

 private:
  std::unique_ptr<glove::sim::SimGlove> glove_;
  std::unique_ptr<device::SimDevice> devices_;
  RowSink* truth_sink_ = nullptr;
  double truth_loop_rate_hz_ = 0.0;
  std::uint64_t truth_reads_ = 0;  // reads since the glove started: the loop tick of the next row
};

}  // namespace hapticd::rig
