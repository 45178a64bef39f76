/* The glove serial wire format (drivers/glove/serial/PROTOCOL.md): encoder and decoder in plain C99
 * so the same source builds for the host (driver, fake glove, fuzz target) and for the ATmega328P
 * firmware (avr-gcc, no C++ library). Pure functions: no I/O, no allocation, no globals but tables.
 *
 * Frame: A5 5A | version | type | length (u16 LE) | payload (length bytes) | CRC-16 (u16 LE) | Fletcher-16 (u16 LE)
 * The CRC (CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection) and the Fletcher-16 checksum
 * (mod 255, independent of the CRC because it is not linear over GF(2)) both cover version..payload.
 * A CRC-16 alone lets 1 in 65536 randomly corrupted frames through; both together about 1 in 4e9.
 * All multi-byte fields are little-endian (the AVR's and the host's native order). */
#ifndef HAPTICD_GLOVE_WIRE_H
#define HAPTICD_GLOVE_WIRE_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
#define GW_CAST(T, x) static_cast<T>(x) /* the inline helpers below are compiled as C++ too */
extern "C" {
#else
#define GW_CAST(T, x) ((T)(x))
#endif

#define GW_SYNC0 0xA5u
#define GW_SYNC1 0x5Au
#define GW_VERSION 1u
#define GW_HEADER_BYTES 6u
#define GW_TRAILER_BYTES 4u /* CRC-16/CCITT-FALSE, Fletcher-16 */
#define GW_OVERHEAD_BYTES (GW_HEADER_BYTES + GW_TRAILER_BYTES)
#define GW_MAX_SENSORS 16u
#define GW_SENSOR_BYTES 22u    /* id, status, acc[3], gyr[3], temp, mag[3] */
#define GW_DATA_FIXED_BYTES 7u /* sequence u16, glove time µs u32, sensor count u8 */
#define GW_MAX_PAYLOAD (GW_DATA_FIXED_BYTES + GW_MAX_SENSORS * GW_SENSOR_BYTES)
#define GW_MAX_FRAME (GW_MAX_PAYLOAD + GW_OVERHEAD_BYTES) /* 369: a 16-sensor data frame */
#define GW_DATA_FRAME_BYTES(n) (GW_OVERHEAD_BYTES + GW_DATA_FIXED_BYTES + (n)*GW_SENSOR_BYTES)

/* Frame types. Glove → host below 0x10, host → glove from 0x10. */
enum gw_type {
  GW_T_DATA = 0x01,           /* one sample of every sensor */
  GW_T_ACK = 0x02,            /* token u8, command type u8, result u8 */
  GW_T_IDENTITY = 0x03,       /* token u8, see gw_identity */
  GW_T_CMD_START = 0x10,      /* token u8: start streaming */
  GW_T_CMD_STOP = 0x11,       /* token u8: stop streaming */
  GW_T_CMD_SET_RANGES = 0x12, /* token u8, acc range u8 (0..3), gyro range u8 (0..3), mag gain u8 (0..7) */
  GW_T_CMD_SET_RATE = 0x13,   /* token u8, frame rate Hz u16, magnetometer rate Hz u16 */
  GW_T_CMD_IDENTIFY = 0x14    /* token u8: answer with GW_T_IDENTITY */
};

enum gw_result { GW_ACK_OK = 0, GW_ACK_BAD_ARGUMENT = 1, GW_ACK_UNKNOWN_COMMAND = 2, GW_ACK_BUSY = 3 };

/* Per-sensor status bits: the same values as hapticd::RawSensorStatus. Bits 5..7 are reserved (0). */
#define GW_ST_PRESENT 0x01u
#define GW_ST_IMU_FRESH 0x02u
#define GW_ST_MAG_FRESH 0x04u
#define GW_ST_MAG_OVERFLOW 0x08u
#define GW_ST_I2C_ERROR 0x10u
#define GW_ST_RESERVED 0xE0u

typedef struct gw_sensor {
  uint8_t id;     /* sensor index in the glove's layout, 0..15, strictly increasing within a frame */
  uint8_t status; /* GW_ST_* bits */
  int16_t acc[3]; /* MPU6050 accelerometer counts */
  int16_t gyr[3]; /* MPU6050 gyroscope counts */
  int16_t temp;   /* MPU6050 temperature counts */
  int16_t mag[3]; /* magnetometer counts x, y, z (HMC5883L order already fixed up) */
} gw_sensor;

typedef struct gw_data_header {
  uint16_t sequence;    /* frame counter, wraps */
  uint32_t time_us;     /* glove clock at the start of the sample, µs, wraps */
  uint8_t sensor_count; /* 0..16 */
} gw_data_header;

/* Magnetometer chip kinds reported by GW_T_IDENTITY. */
enum gw_mag_kind { GW_MAG_NONE = 0, GW_MAG_HMC5883L = 1, GW_MAG_QMC5883L = 2 };

typedef struct gw_identity {
  uint8_t token;
  uint8_t fw_major, fw_minor;
  uint8_t sensor_count; /* sensors found at boot */
  uint16_t sensor_mask; /* bit i: sensor id i answered */
  uint16_t frame_rate_hz;
  uint8_t mag_kind[GW_MAX_SENSORS];
  /* the ranges in use (firmware >= 1.1; a 1.0 IDENTITY ends before them: ranges_known = 0) */
  uint8_t ranges_known;
  uint8_t acc_range, gyro_range, mag_gain; /* the SET_RANGES codes */
} gw_identity;
#define GW_IDENTITY_V10_BYTES (8u + GW_MAX_SENSORS) /* firmware 1.0: no ranges */
#define GW_IDENTITY_BYTES (GW_IDENTITY_V10_BYTES + 3u)

/* Result of gw_check: */
enum gw_check_result {
  GW_NEED_MORE = 0,   /* a plausible frame start; not enough bytes yet */
  GW_FRAME_OK = 1,    /* a complete frame with a valid CRC of *frame_len bytes */
  GW_BAD_SYNC = -1,   /* buf does not start with the sync bytes */
  GW_BAD_HEADER = -2, /* version, type or length impossible */
  GW_BAD_CRC = -3     /* the CRC or the Fletcher checksum disagrees */
};

uint16_t gw_crc16_update(uint16_t crc, const uint8_t* data, size_t n);
static inline uint16_t gw_crc16(const uint8_t* data, size_t n) { return gw_crc16_update(0xFFFFu, data, n); }
/* Fletcher-16: low byte sum1, high byte sum2, both mod 255, starting at 0. */
uint16_t gw_fletcher16(const uint8_t* data, size_t n);

/* Writes the header for a payload of payload_len bytes; returns GW_HEADER_BYTES. */
size_t gw_put_header(uint8_t* frame, uint8_t type, uint16_t payload_len);
/* Appends the trailer after header + payload (already in frame); returns the frame's total length. */
size_t gw_put_trailer(uint8_t* frame, uint16_t payload_len);

/* Encoders write a whole frame into out (capacity cap) and return its length, or 0 if cap is too
 * small or the arguments are invalid. */
size_t gw_encode_data(uint8_t* out, size_t cap, const gw_data_header* h, const gw_sensor* sensors);
size_t gw_encode_sensor(uint8_t* out, const gw_sensor* s); /* GW_SENSOR_BYTES bytes */
size_t gw_encode_frame(uint8_t* out, size_t cap, uint8_t type, const uint8_t* payload, uint16_t len);
size_t gw_encode_ack(uint8_t* out, size_t cap, uint8_t token, uint8_t command, uint8_t result);
size_t gw_encode_identity(uint8_t* out, size_t cap, const gw_identity* id);

/* Checks whether buf (n bytes) starts with a complete valid frame. Reads at most n bytes. */
int gw_check(const uint8_t* buf, size_t n, size_t* frame_len);
/* Header checks only (needs n >= GW_HEADER_BYTES): 1 if the version, type and length are possible. */
int gw_header_plausible(const uint8_t* hdr);

static inline uint8_t gw_frame_type(const uint8_t* frame) { return frame[3]; }
static inline uint16_t gw_frame_payload_len(const uint8_t* frame) {
  return GW_CAST(uint16_t, frame[4] | GW_CAST(uint16_t, frame[5] << 8));
}
static inline const uint8_t* gw_frame_payload(const uint8_t* frame) { return frame + GW_HEADER_BYTES; }

/* Decodes a GW_T_DATA payload. Returns 1 and fills h and sensors[0..count) when the payload is
 * well-formed (length matches the count, ids strictly increasing and < 16, reserved bits clear). */
int gw_decode_data(const uint8_t* payload, uint16_t len, gw_data_header* h, gw_sensor* sensors);
int gw_decode_ack(const uint8_t* payload, uint16_t len, uint8_t* token, uint8_t* command, uint8_t* result);
int gw_decode_identity(const uint8_t* payload, uint16_t len, gw_identity* id);

static inline void gw_put_u16(uint8_t* p, uint16_t v) {
  p[0] = GW_CAST(uint8_t, v);
  p[1] = GW_CAST(uint8_t, v >> 8);
}
static inline uint16_t gw_get_u16(const uint8_t* p) { return GW_CAST(uint16_t, p[0] | GW_CAST(uint16_t, p[1] << 8)); }

#ifdef __cplusplus
}
#endif

#endif /* HAPTICD_GLOVE_WIRE_H */
