// Glove firmware for the seed paper's hardware: an Arduino Nano (ATmega328P, 16 MHz) reading up to
// 12 MPU6050 boards, each with an HMC5883L or QMC5883L magnetometer, through TCA9548A I2C
// multiplexers, and streaming raw counts to the host in the protocol of
// drivers/glove/serial/PROTOCOL.md. Bare avr-libc: no Arduino core.
//
// Wiring: muxes at 0x70 and 0x71 (A0 high on the second) share the Nano's SDA/SCL (A4/A5); one
// sensor board per mux channel (the MPU6050 at 0x68, its magnetometer at 0x1E or 0x0D). A second
// MPU6050 at 0x69 on a channel is read too, without a magnetometer (the two would collide).
// Sensor ids are given in scan order: mux 0x70 channels 0..7, then mux 0x71; at 0x68 before 0x69.
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/wdt.h>

#include "drivers/glove/firmware/fw_core.h"
#include "drivers/glove/firmware/hw.h"
#include "drivers/glove/serial/glove_wire.h"

#ifndef GLOVE_BAUD
#define GLOVE_BAUD 500000UL
#endif

namespace {

constexpr uint8_t kMuxBase = 0x70;
constexpr uint8_t kMuxCount = 2;
constexpr uint8_t kMpuAddr[2] = {0x68, 0x69};
constexpr uint8_t kHmcAddr = 0x1E;
constexpr uint8_t kQmcAddr = 0x0D;

struct Slot {
  uint8_t mux;      // 0..kMuxCount-1
  uint8_t channel;  // 0..7
  uint8_t mpu;      // I2C address
  uint8_t mag;      // GW_MAG_*
  int16_t last_mag[3];
};

Slot slots[fw::kMaxSlots];
fw::Inventory inventory;
fw::Config config;
uint8_t selected_mux = 0xFF, selected_channel = 0xFF;

// Two frame buffers: one is filled while the other is on the wire.
uint8_t tx[2][GW_DATA_FRAME_BYTES(fw::kMaxSlots)];
uint8_t answer[GW_OVERHEAD_BYTES + GW_IDENTITY_BYTES];

bool select(uint8_t mux, uint8_t channel) {
  if (mux == selected_mux && channel == selected_channel) return true;
  if (selected_mux != mux && selected_mux < kMuxCount) {
    const uint8_t off = 0;  // disconnect the other mux's channels: same addresses behind both
    hw::twi_write(static_cast<uint8_t>(kMuxBase + selected_mux), &off, 1);
  }
  const uint8_t bit = static_cast<uint8_t>(1u << channel);
  const bool ok = hw::twi_write(static_cast<uint8_t>(kMuxBase + mux), &bit, 1);
  selected_mux = ok ? mux : 0xFF;
  selected_channel = ok ? channel : 0xFF;
  return ok;
}

void configure_mpu(uint8_t a) {
  hw::twi_write_reg(a, 0x6B, 0x01);  // PWR_MGMT_1: wake, PLL on the X gyro
  hw::twi_write_reg(a, 0x1A, 0x03);  // CONFIG: DLPF 44 Hz → 1 kHz internal rate
  hw::twi_write_reg(a, 0x19, 0x00);  // SMPLRT_DIV: 1 kHz
  hw::twi_write_reg(a, 0x1B, static_cast<uint8_t>(config.gyro_range << 3));
  hw::twi_write_reg(a, 0x1C, static_cast<uint8_t>(config.acc_range << 3));
  hw::twi_write_reg(a, 0x38, 0x01);  // INT_ENABLE: DATA_RDY, so INT_STATUS says "fresh"
}

void configure_mag(uint8_t kind) {
  if (kind == GW_MAG_HMC5883L) {
    hw::twi_write_reg(kHmcAddr, 0x00, static_cast<uint8_t>(fw::hmc_rate_code(config.mag_rate_hz) << 2));  // CRA
    hw::twi_write_reg(kHmcAddr, 0x01, static_cast<uint8_t>(config.mag_gain << 5));                        // CRB
    hw::twi_write_reg(kHmcAddr, 0x02, 0x00);                                                              // continuous
  } else if (kind == GW_MAG_QMC5883L) {
    hw::twi_write_reg(kQmcAddr, 0x0B, 0x01);           // SET/RESET period
    const uint8_t rng = config.mag_gain >= 4 ? 1 : 0;  // ±2 G or ±8 G
    hw::twi_write_reg(kQmcAddr, 0x09,
                      static_cast<uint8_t>((rng << 4) | (fw::qmc_rate_code(config.mag_rate_hz) << 2) | 0x01));
  }
}

// HMC5883L: identification registers 10..12 read "H43". QMC5883L: chip id register 0x0D reads 0xFF.
uint8_t detect_mag() {
  uint8_t id[3] = {};
  if (hw::twi_read_regs(kHmcAddr, 0x0A, id, 3) && id[0] == 'H' && id[1] == '4' && id[2] == '3') return GW_MAG_HMC5883L;
  uint8_t chip = 0;
  if (hw::twi_read_regs(kQmcAddr, 0x0D, &chip, 1) && chip == 0xFF) return GW_MAG_QMC5883L;
  return GW_MAG_NONE;
}

void scan() {
  inventory = fw::Inventory{};
  for (uint8_t m = 0; m < kMuxCount; ++m) {
    if (!hw::twi_probe(static_cast<uint8_t>(kMuxBase + m))) continue;
    for (uint8_t c = 0; c < 8; ++c) {
      if (!select(m, c)) continue;
      for (uint8_t k = 0; k < 2; ++k) {
        if (inventory.count >= fw::kMaxSlots) return;
        uint8_t who = 0;  // WHO_AM_I reads 0x68 whatever the address pin
        if (!hw::twi_read_regs(kMpuAddr[k], 0x75, &who, 1) || (who & 0x7E) != 0x68) continue;
        Slot& s = slots[inventory.count];
        s.mux = m;
        s.channel = c;
        s.mpu = kMpuAddr[k];
        s.mag = k == 0 ? detect_mag() : static_cast<uint8_t>(GW_MAG_NONE);
        inventory.mag_kind[inventory.count] = s.mag;
        inventory.mask = static_cast<uint16_t>(inventory.mask | (1u << inventory.count));
        ++inventory.count;
      }
    }
  }
}

void configure_all() {
  for (uint8_t i = 0; i < inventory.count; ++i) {
    if (!select(slots[i].mux, slots[i].channel)) continue;
    configure_mpu(slots[i].mpu);
    configure_mag(slots[i].mag);
  }
}

void read_slot(uint8_t i, gw_sensor* s) {
  Slot& slot = slots[i];
  s->id = i;
  s->status = 0;
  if (!select(slot.mux, slot.channel)) {
    s->status = GW_ST_I2C_ERROR;
    return;
  }
  uint8_t regs[fw::kMpuBurstBytes];
  if (!hw::twi_read_regs(slot.mpu, 0x3A, regs, fw::kMpuBurstBytes)) {
    s->status = GW_ST_I2C_ERROR;
    return;
  }
  s->status = GW_ST_PRESENT;
  fw::pack_mpu(regs, s);
  uint8_t mag[fw::kMagBurstBytes];
  uint8_t st = 0;
  bool fresh = false;
  if (slot.mag == GW_MAG_HMC5883L) {
    if (hw::twi_read_regs(kHmcAddr, 0x09, &st, 1) && (st & 0x01) && hw::twi_read_regs(kHmcAddr, 0x03, mag, 6)) {
      fw::pack_hmc(mag, s);
      fresh = true;
    }
  } else if (slot.mag == GW_MAG_QMC5883L) {
    if (hw::twi_read_regs(kQmcAddr, 0x06, &st, 1) && (st & 0x01) && hw::twi_read_regs(kQmcAddr, 0x00, mag, 6)) {
      fw::pack_qmc(mag, (st & 0x02) != 0, s);
      fresh = true;
    }
  }
  if (fresh) {
    s->status = static_cast<uint8_t>(s->status | GW_ST_MAG_FRESH);
    for (uint8_t k = 0; k < 3; ++k) slot.last_mag[k] = s->mag[k];
  } else {
    for (uint8_t k = 0; k < 3; ++k) s->mag[k] = slot.last_mag[k];  // repeat the last sample, not fresh
  }
}

// Builds one data frame into buf; returns its length.
size_t sample_frame(uint8_t* buf, uint16_t sequence) {
  fw::FrameBuilder b;
  b.begin(buf, sequence, hw::micros(), inventory.count);
  for (uint8_t i = 0; i < inventory.count; ++i) {
    gw_sensor s{};
    read_slot(i, &s);
    b.add(s);
  }
  return b.finish();
}

fw::CommandReader commands;

void poll_commands() {
  for (int b = hw::uart_read(); b >= 0; b = hw::uart_read()) {
    const uint8_t* f = commands.feed(static_cast<uint8_t>(b));
    if (!f) continue;
    const size_t n = fw::handle_command(f, &config, &inventory, answer, sizeof answer);
    if (n == 0) continue;
    while (hw::uart_tx_busy()) {
    }
    hw::uart_send(answer, n);  // answers go between data frames
  }
}

}  // namespace

int main() {
  wdt_disable();
  hw::clock_init();
  hw::uart_init(GLOVE_BAUD);
  hw::twi_init(400000);
  sei();
  scan();
  configure_all();
  wdt_enable(WDTO_250MS);  // a hung bus resets the glove; the host sees a sequence restart

  uint16_t sequence = 0;
  uint8_t which = 0;
  uint32_t next = hw::micros();
  for (;;) {
    wdt_reset();
    poll_commands();
    if (config.sensors_dirty) {
      config.sensors_dirty = false;
      configure_all();
    }
    if (!config.streaming) continue;
    const uint32_t period = 1000000UL / config.frame_rate_hz;
    if (static_cast<int32_t>(hw::micros() - next) < 0) continue;
    next += period;
    if (static_cast<int32_t>(hw::micros() - next) > static_cast<int32_t>(period))
      next = hw::micros();  // too slow: don't catch up
    const size_t n = sample_frame(tx[which], sequence++);
    while (hw::uart_tx_busy()) {
    }
    hw::uart_send(tx[which], n);
    which ^= 1u;
  }
}
