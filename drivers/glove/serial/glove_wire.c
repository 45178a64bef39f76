/* The glove serial wire format; see glove_wire.h and PROTOCOL.md. */
#include "drivers/glove/serial/glove_wire.h"

#if defined(__AVR__) && !defined(GW_CRC_NO_TABLE)
#define GW_CRC_NO_TABLE 1
#endif

#ifdef GW_CRC_NO_TABLE
/* Table-free CRC-16/CCITT (poly 0x1021, MSB first): a handful of shifts per byte, no 512-byte table
 * in the AVR's flash. Gives exactly the table's result (tested on the host with GW_CRC_NO_TABLE). */
uint16_t gw_crc16_update(uint16_t crc, const uint8_t* data, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    crc = (uint16_t)((crc >> 8) | (crc << 8));
    crc ^= data[i];
    crc ^= (uint16_t)((crc & 0xFFu) >> 4);
    crc ^= (uint16_t)(crc << 12);
    crc ^= (uint16_t)((crc & 0xFFu) << 5);
  }
  return crc;
}
#else
#include "drivers/glove/serial/glove_crc_tables.inc"

/* Slicing-by-8: eight bytes per step through eight tables (4 KiB), ~4x the speed of one table. */
uint16_t gw_crc16_update(uint16_t crc, const uint8_t* data, size_t n) {
  const uint16_t(*t)[256] = gw_crc_table8;
  while (n >= 8) {
    crc = (uint16_t)(t[7][data[0] ^ (crc >> 8)] ^ t[6][data[1] ^ (crc & 0xFFu)] ^ t[5][data[2]] ^ t[4][data[3]] ^
                     t[3][data[4]] ^ t[2][data[5]] ^ t[1][data[6]] ^ t[0][data[7]]);
    data += 8;
    n -= 8;
  }
  for (size_t i = 0; i < n; ++i) crc = (uint16_t)((crc << 8) ^ t[0][((crc >> 8) ^ data[i]) & 0xFFu]);
  return crc;
}
#endif

size_t gw_put_header(uint8_t* frame, uint8_t type, uint16_t payload_len) {
  frame[0] = GW_SYNC0;
  frame[1] = GW_SYNC1;
  frame[2] = GW_VERSION;
  frame[3] = type;
  gw_put_u16(frame + 4, payload_len);
  return GW_HEADER_BYTES;
}

uint16_t gw_fletcher16(const uint8_t* data, size_t n) {
  /* deferred reduction: with n <= GW_MAX_FRAME the 32-bit sums cannot overflow; four bytes a step */
  uint32_t s1 = 0, s2 = 0;
  size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const uint32_t b0 = data[i], b1 = data[i + 1], b2 = data[i + 2], b3 = data[i + 3];
    s2 += 4u * s1 + 4u * b0 + 3u * b1 + 2u * b2 + b3;
    s1 += b0 + b1 + b2 + b3;
  }
  for (; i < n; ++i) {
    s1 += data[i];
    s2 += s1;
  }
  return (uint16_t)((s1 % 255u) | ((s2 % 255u) << 8));
}

size_t gw_put_trailer(uint8_t* frame, uint16_t payload_len) {
  const size_t covered = 4u + payload_len; /* version, type, length, payload */
  gw_put_u16(frame + 2 + covered, gw_crc16(frame + 2, covered));
  gw_put_u16(frame + 4 + covered, gw_fletcher16(frame + 2, covered));
  return GW_OVERHEAD_BYTES + payload_len;
}

static void put_i16(uint8_t* p, int16_t v) { gw_put_u16(p, (uint16_t)v); }
static int16_t get_i16(const uint8_t* p) { return (int16_t)gw_get_u16(p); }

size_t gw_encode_sensor(uint8_t* out, const gw_sensor* s) {
  out[0] = s->id;
  out[1] = s->status;
  for (int i = 0; i < 3; ++i) put_i16(out + 2 + 2 * i, s->acc[i]);
  for (int i = 0; i < 3; ++i) put_i16(out + 8 + 2 * i, s->gyr[i]);
  put_i16(out + 14, s->temp);
  for (int i = 0; i < 3; ++i) put_i16(out + 16 + 2 * i, s->mag[i]);
  return GW_SENSOR_BYTES;
}

size_t gw_encode_data(uint8_t* out, size_t cap, const gw_data_header* h, const gw_sensor* sensors) {
  if (h->sensor_count > GW_MAX_SENSORS) return 0;
  const uint16_t len = (uint16_t)(GW_DATA_FIXED_BYTES + h->sensor_count * GW_SENSOR_BYTES);
  if (cap < (size_t)len + GW_OVERHEAD_BYTES) return 0;
  uint8_t* p = out + gw_put_header(out, GW_T_DATA, len);
  gw_put_u16(p, h->sequence);
  gw_put_u16(p + 2, (uint16_t)h->time_us);
  gw_put_u16(p + 4, (uint16_t)(h->time_us >> 16));
  p[6] = h->sensor_count;
  p += GW_DATA_FIXED_BYTES;
  for (uint8_t i = 0; i < h->sensor_count; ++i) p += gw_encode_sensor(p, &sensors[i]);
  return gw_put_trailer(out, len);
}

size_t gw_encode_frame(uint8_t* out, size_t cap, uint8_t type, const uint8_t* payload, uint16_t len) {
  if (len > GW_MAX_PAYLOAD || cap < (size_t)len + GW_OVERHEAD_BYTES) return 0;
  gw_put_header(out, type, len);
  for (uint16_t i = 0; i < len; ++i) out[GW_HEADER_BYTES + i] = payload[i];
  return gw_put_trailer(out, len);
}

size_t gw_encode_ack(uint8_t* out, size_t cap, uint8_t token, uint8_t command, uint8_t result) {
  const uint8_t p[3] = {token, command, result};
  return gw_encode_frame(out, cap, GW_T_ACK, p, 3);
}

size_t gw_encode_identity(uint8_t* out, size_t cap, const gw_identity* id) {
  uint8_t p[GW_IDENTITY_BYTES];
  p[0] = id->token;
  p[1] = id->fw_major;
  p[2] = id->fw_minor;
  p[3] = id->sensor_count;
  gw_put_u16(p + 4, id->sensor_mask);
  gw_put_u16(p + 6, id->frame_rate_hz);
  for (unsigned i = 0; i < GW_MAX_SENSORS; ++i) p[8 + i] = id->mag_kind[i];
  p[GW_IDENTITY_V10_BYTES] = id->acc_range;
  p[GW_IDENTITY_V10_BYTES + 1] = id->gyro_range;
  p[GW_IDENTITY_V10_BYTES + 2] = id->mag_gain;
  return gw_encode_frame(out, cap, GW_T_IDENTITY, p, GW_IDENTITY_BYTES);
}

/* The payload length each type must have; data frames: 7 + 22·n, n ≤ 16. */
int gw_header_plausible(const uint8_t* hdr) {
  if (hdr[2] != GW_VERSION) return 0;
  const uint16_t len = gw_frame_payload_len(hdr);
  switch (hdr[3]) {
    case GW_T_DATA:
      return len >= GW_DATA_FIXED_BYTES && len <= GW_MAX_PAYLOAD && (len - GW_DATA_FIXED_BYTES) % GW_SENSOR_BYTES == 0;
    case GW_T_ACK:
      return len == 3;
    case GW_T_IDENTITY:
      return len == GW_IDENTITY_BYTES || len == GW_IDENTITY_V10_BYTES;
    case GW_T_CMD_START:
    case GW_T_CMD_STOP:
    case GW_T_CMD_IDENTIFY:
      return len == 1;
    case GW_T_CMD_SET_RANGES:
      return len == 4;
    case GW_T_CMD_SET_RATE:
      return len == 5;
    default:
      return 0;
  }
}

int gw_check(const uint8_t* buf, size_t n, size_t* frame_len) {
  if (n >= 1 && buf[0] != GW_SYNC0) return GW_BAD_SYNC;
  if (n >= 2 && buf[1] != GW_SYNC1) return GW_BAD_SYNC;
  if (n < GW_HEADER_BYTES) return GW_NEED_MORE;
  if (!gw_header_plausible(buf)) return GW_BAD_HEADER;
  const uint16_t len = gw_frame_payload_len(buf);
  const size_t total = (size_t)len + GW_OVERHEAD_BYTES;
  if (n < total) return GW_NEED_MORE;
  if (gw_crc16(buf + 2, 4u + len) != gw_get_u16(buf + GW_HEADER_BYTES + len)) return GW_BAD_CRC;
  if (gw_fletcher16(buf + 2, 4u + len) != gw_get_u16(buf + GW_HEADER_BYTES + len + 2)) return GW_BAD_CRC;
  if (frame_len) *frame_len = total;
  return GW_FRAME_OK;
}

int gw_decode_data(const uint8_t* payload, uint16_t len, gw_data_header* h, gw_sensor* sensors) {
  if (len < GW_DATA_FIXED_BYTES) return 0;
  const uint8_t count = payload[6];
  if (count > GW_MAX_SENSORS || len != GW_DATA_FIXED_BYTES + count * GW_SENSOR_BYTES) return 0;
  h->sequence = gw_get_u16(payload);
  h->time_us = (uint32_t)gw_get_u16(payload + 2) | ((uint32_t)gw_get_u16(payload + 4) << 16);
  h->sensor_count = count;
  const uint8_t* p = payload + GW_DATA_FIXED_BYTES;
  int last_id = -1;
  for (uint8_t k = 0; k < count; ++k, p += GW_SENSOR_BYTES) {
    gw_sensor* s = &sensors[k];
    s->id = p[0];
    s->status = p[1];
    if (s->id >= GW_MAX_SENSORS || (int)s->id <= last_id || (s->status & GW_ST_RESERVED)) return 0;
    last_id = s->id;
    for (int i = 0; i < 3; ++i) s->acc[i] = get_i16(p + 2 + 2 * i);
    for (int i = 0; i < 3; ++i) s->gyr[i] = get_i16(p + 8 + 2 * i);
    s->temp = get_i16(p + 14);
    for (int i = 0; i < 3; ++i) s->mag[i] = get_i16(p + 16 + 2 * i);
  }
  return 1;
}

int gw_decode_ack(const uint8_t* payload, uint16_t len, uint8_t* token, uint8_t* command, uint8_t* result) {
  if (len != 3) return 0;
  *token = payload[0];
  *command = payload[1];
  *result = payload[2];
  return 1;
}

int gw_decode_identity(const uint8_t* payload, uint16_t len, gw_identity* id) {
  if (len != GW_IDENTITY_BYTES && len != GW_IDENTITY_V10_BYTES) return 0;
  id->token = payload[0];
  id->fw_major = payload[1];
  id->fw_minor = payload[2];
  id->sensor_count = payload[3];
  id->sensor_mask = gw_get_u16(payload + 4);
  id->frame_rate_hz = gw_get_u16(payload + 6);
  for (unsigned i = 0; i < GW_MAX_SENSORS; ++i) id->mag_kind[i] = payload[8 + i];
  id->ranges_known = len == GW_IDENTITY_BYTES;
  id->acc_range = id->ranges_known ? payload[GW_IDENTITY_V10_BYTES] : 0;
  id->gyro_range = id->ranges_known ? payload[GW_IDENTITY_V10_BYTES + 1] : 0;
  id->mag_gain = id->ranges_known ? payload[GW_IDENTITY_V10_BYTES + 2] : 0;
  return 1;
}
