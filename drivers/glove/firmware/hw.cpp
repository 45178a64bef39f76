#include "drivers/glove/firmware/hw.h"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <util/atomic.h>

namespace hw {
namespace {

constexpr uint16_t kTwiSpin = 4000;  // ≈ 1 ms at 16 MHz: far longer than one byte at 400 kHz

bool twi_wait() {
  for (uint16_t i = 0; i < kTwiSpin; ++i)
    if (TWCR & _BV(TWINT)) return true;
  return false;
}
uint8_t twi_status() { return TWSR & 0xF8; }

void twi_stop() {
  TWCR = _BV(TWINT) | _BV(TWSTO) | _BV(TWEN);
  for (uint16_t i = 0; i < kTwiSpin && (TWCR & _BV(TWSTO)); ++i) {
  }
}

void twi_reset() {
  TWCR = 0;
  TWCR = _BV(TWEN);
}

// START (or repeated START) and address; addr_rw = addr << 1 | read.
bool twi_start(uint8_t addr_rw) {
  TWCR = _BV(TWINT) | _BV(TWSTA) | _BV(TWEN);
  if (!twi_wait()) return false;
  const uint8_t s = twi_status();
  if (s != 0x08 && s != 0x10) return false;
  TWDR = addr_rw;
  TWCR = _BV(TWINT) | _BV(TWEN);
  if (!twi_wait()) return false;
  const uint8_t a = twi_status();
  return a == 0x18 || a == 0x40;  // SLA+W ack, SLA+R ack
}

bool twi_put(uint8_t b) {
  TWDR = b;
  TWCR = _BV(TWINT) | _BV(TWEN);
  return twi_wait() && twi_status() == 0x28;
}

bool fail() {
  twi_stop();
  twi_reset();
  return false;
}

// USART buffers
volatile const uint8_t* tx_ptr = nullptr;
volatile uint16_t tx_left = 0;
constexpr uint8_t kRxCap = 64;  // power of two
volatile uint8_t rx_buf[kRxCap];
volatile uint8_t rx_head = 0, rx_tail = 0;

volatile uint32_t clock_overflows = 0;

}  // namespace

void twi_init(uint32_t scl_hz) {
  TWSR = 0;  // prescaler 1
  TWBR = static_cast<uint8_t>((F_CPU / scl_hz - 16) / 2);
  TWCR = _BV(TWEN);
}

bool twi_probe(uint8_t addr) {
  const bool ok = twi_start(static_cast<uint8_t>(addr << 1));
  if (!ok) return fail();
  twi_stop();
  return true;
}

bool twi_write(uint8_t addr, const uint8_t* data, uint8_t n) {
  if (!twi_start(static_cast<uint8_t>(addr << 1))) return fail();
  for (uint8_t i = 0; i < n; ++i)
    if (!twi_put(data[i])) return fail();
  twi_stop();
  return true;
}

bool twi_write_reg(uint8_t addr, uint8_t reg, uint8_t value) {
  const uint8_t d[2] = {reg, value};
  return twi_write(addr, d, 2);
}

bool twi_read_regs(uint8_t addr, uint8_t reg, uint8_t* out, uint8_t n) {
  if (!twi_start(static_cast<uint8_t>(addr << 1)) || !twi_put(reg)) return fail();
  if (!twi_start(static_cast<uint8_t>(addr << 1 | 1))) return fail();
  for (uint8_t i = 0; i < n; ++i) {
    const bool last = i + 1 == n;
    TWCR = static_cast<uint8_t>(_BV(TWINT) | _BV(TWEN) | (last ? 0 : _BV(TWEA)));
    if (!twi_wait() || twi_status() != (last ? 0x58 : 0x50)) return fail();
    out[i] = TWDR;
  }
  twi_stop();
  return true;
}

void uart_init(uint32_t baud) {
  const uint16_t ubrr = static_cast<uint16_t>((F_CPU + 4 * baud) / (8 * baud) - 1);
  UBRR0H = static_cast<uint8_t>(ubrr >> 8);
  UBRR0L = static_cast<uint8_t>(ubrr);
  UCSR0A = _BV(U2X0);
  UCSR0C = _BV(UCSZ01) | _BV(UCSZ00);  // 8N1
  UCSR0B = _BV(RXEN0) | _BV(TXEN0) | _BV(RXCIE0);
}

bool uart_tx_busy() { return tx_left != 0 || !(UCSR0A & _BV(TXC0)); }

void uart_send(const uint8_t* data, size_t n) {
  if (n == 0) return;
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
    tx_ptr = data;
    tx_left = static_cast<uint16_t>(n);
    UCSR0A = static_cast<uint8_t>(UCSR0A | _BV(TXC0));  // writing 1 clears "transmit complete"
  }
  UCSR0B = static_cast<uint8_t>(UCSR0B | _BV(UDRIE0));
}

int uart_read() {
  if (rx_head == rx_tail) return -1;
  const uint8_t b = rx_buf[rx_tail];
  rx_tail = static_cast<uint8_t>((rx_tail + 1) & (kRxCap - 1));
  return b;
}

void clock_init() {
  TCCR1A = 0;
  TCCR1B = _BV(CS11);  // clk/8: 2 MHz, overflow every 32.768 ms
  TIMSK1 = _BV(TOIE1);
}

uint32_t micros() {
  uint32_t ovf;
  uint16_t cnt;
  ATOMIC_BLOCK(ATOMIC_RESTORESTATE) {
    ovf = clock_overflows;
    cnt = TCNT1;
    if ((TIFR1 & _BV(TOV1)) && cnt < 0x8000) ++ovf;  // an overflow not yet serviced
  }
  // each overflow is 65536 ticks = 32768 µs; the sum wraps at 2^32 µs, as the wire's time field does
  return ovf * 32768u + (cnt >> 1);
}

}  // namespace hw

ISR(USART_UDRE_vect) {
  if (hw::tx_left) {
    UDR0 = *hw::tx_ptr;
    hw::tx_ptr = hw::tx_ptr + 1;
    hw::tx_left = static_cast<uint16_t>(hw::tx_left - 1);
  }
  if (!hw::tx_left) UCSR0B = static_cast<uint8_t>(UCSR0B & ~_BV(UDRIE0));
}

ISR(USART_RX_vect) {
  const uint8_t b = UDR0;
  const uint8_t next = static_cast<uint8_t>((hw::rx_head + 1) & (hw::kRxCap - 1));
  if (next != hw::rx_tail) {  // full: the byte is lost; the command's checksum will tell
    hw::rx_buf[hw::rx_head] = b;
    hw::rx_head = next;
  }
}

ISR(TIMER1_OVF_vect) { hw::clock_overflows = hw::clock_overflows + 1; }
