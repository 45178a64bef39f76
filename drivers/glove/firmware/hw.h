// ATmega328P peripherals written on avr-libc alone (no Arduino core): TWI (I2C) master, USART with
// interrupt-driven transmit and receive, and a microsecond clock on Timer1.
#pragma once

#include <stddef.h>
#include <stdint.h>

namespace hw {

// TWI at scl_hz (400 kHz for the MPU6050/HMC5883L/TCA9548A). Every call gives up after a bounded
// wait (a stuck bus, an unplugged board) and returns false instead of hanging the glove.
void twi_init(uint32_t scl_hz);
bool twi_probe(uint8_t addr);
bool twi_write(uint8_t addr, const uint8_t* data, uint8_t n);
bool twi_write_reg(uint8_t addr, uint8_t reg, uint8_t value);
bool twi_read_regs(uint8_t addr, uint8_t reg, uint8_t* out, uint8_t n);

// USART0, 8N1, double speed (U2X): 500 k and 1 M are exact at 16 MHz, 57600 is -0.8 %.
void uart_init(uint32_t baud);
bool uart_tx_busy();
// Starts sending n bytes from data (which must stay untouched until uart_tx_busy() is false).
void uart_send(const uint8_t* data, size_t n);
// Next received byte, or -1.
int uart_read();

// Microseconds since boot (wraps after 71 minutes), 0.5 µs resolution.
void clock_init();
uint32_t micros();

}  // namespace hw
