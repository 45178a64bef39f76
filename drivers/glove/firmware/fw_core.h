// Glove firmware logic that has no hardware in it: register images → wire sensor blocks, and the
// host commands → configuration + answer frames. Plain C++ without the standard library, so the same
// source builds with avr-g++ for the ATmega328P and with the host compiler for the tests
// (tests/drivers/glove/firmware/).
#pragma once

#include <stddef.h>
#include <stdint.h>

#include "drivers/glove/serial/glove_wire.h"

namespace fw {

constexpr uint8_t kFwMajor = 1;
constexpr uint8_t kFwMinor = 1;    // 1.1: IDENTITY reports the ranges in use
constexpr uint8_t kMaxSlots = 12;  // sensors the firmware reads (the paper's glove)

// MPU6050 registers 0x3A..0x48: INT_STATUS, ACCEL_X..Z, TEMP, GYRO_X..Z (big-endian).
constexpr uint8_t kMpuBurstBytes = 15;
// HMC5883L data 0x03..0x08 (X, Z, Y big-endian); QMC5883L data 0x00..0x05 (X, Y, Z little-endian).
constexpr uint8_t kMagBurstBytes = 6;

// MPU burst → accelerometer, temperature, gyroscope counts; sets GW_ST_IMU_FRESH from DATA_RDY.
void pack_mpu(const uint8_t regs[kMpuBurstBytes], gw_sensor* s);
// HMC5883L data registers (X Z Y order) → mag x y z; flags GW_ST_MAG_OVERFLOW on -4096.
void pack_hmc(const uint8_t regs[kMagBurstBytes], gw_sensor* s);
// QMC5883L data registers → mag x y z; overflow comes from its status register's OVL bit.
void pack_qmc(const uint8_t regs[kMagBurstBytes], bool overflow, gw_sensor* s);

// Assembles a data frame in place, sensor by sensor, so no sensor array is kept in the AVR's RAM.
class FrameBuilder {
 public:
  void begin(uint8_t* buf, uint16_t sequence, uint32_t time_us, uint8_t count);
  void add(const gw_sensor& s);
  size_t finish();  // writes the trailer; returns the frame's length

 private:
  uint8_t* buf_ = nullptr;
  uint8_t* p_ = nullptr;
  uint16_t len_ = 0;
};

struct Config {
  bool streaming = true;   // the glove streams from power-on; START/STOP toggle it
  uint8_t acc_range = 1;   // 0..3: ±2/4/8/16 g (default ±4 g, notes/hand.md)
  uint8_t gyro_range = 3;  // 0..3: ±250/500/1000/2000 °/s (default ±2000: fingers exceed 500 °/s)
  uint8_t mag_gain = 1;    // HMC5883L GN 0..7 (default ±1.3 Ga); QMC: 0..3 → ±2 G, 4..7 → ±8 G
  uint16_t frame_rate_hz = 100;
  uint16_t mag_rate_hz = 75;
  bool sensors_dirty = false;  // ranges changed: reconfigure the chips
};

struct Inventory {
  uint8_t count = 0;
  uint16_t mask = 0;
  uint8_t mag_kind[GW_MAX_SENSORS] = {};
};

// Handles one complete, checked frame from the host. Writes the answer (ACK or IDENTITY) into out
// and returns its length (0 for frames that get no answer: glove → host types).
size_t handle_command(const uint8_t* frame, Config* cfg, const Inventory* inv, uint8_t* out, size_t cap);

// HMC5883L CRA data-output-rate code for a rate in Hz (nearest at or above, up to 75 Hz).
uint8_t hmc_rate_code(uint16_t hz);
// QMC5883L ODR code (10/50/100/200 Hz).
uint8_t qmc_rate_code(uint16_t hz);

// Accumulates bytes from the UART into a linear buffer and yields checked frames (a small FrameParser).
class CommandReader {
 public:
  // Feeds one byte; returns a pointer to a complete valid frame or nullptr.
  const uint8_t* feed(uint8_t b);

 private:
  static constexpr uint8_t kCap = 32;  // commands are at most 6 + 5 + 4 bytes
  uint8_t buf_[kCap] = {};
  uint8_t n_ = 0;
};

}  // namespace fw
