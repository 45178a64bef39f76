#include "drivers/glove/replay/glove_log.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <memory>

#include "drivers/glove/serial/glove_wire.h"
#include "engine/core/error.h"
#include "engine/core/input_file.h"

namespace hapticd::glove {
namespace {

void put_u16(std::vector<uint8_t>& o, uint16_t v) {
  o.push_back(static_cast<uint8_t>(v));
  o.push_back(static_cast<uint8_t>(v >> 8));
}
void put_u32(std::vector<uint8_t>& o, uint32_t v) {
  put_u16(o, static_cast<uint16_t>(v));
  put_u16(o, static_cast<uint16_t>(v >> 16));
}
void put_u64(std::vector<uint8_t>& o, uint64_t v) {
  put_u32(o, static_cast<uint32_t>(v));
  put_u32(o, static_cast<uint32_t>(v >> 32));
}
uint16_t get_u16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
uint32_t get_u32(const uint8_t* p) { return get_u16(p) | (static_cast<uint32_t>(get_u16(p + 2)) << 16); }
uint64_t get_u64(const uint8_t* p) { return get_u32(p) | (static_cast<uint64_t>(get_u32(p + 4)) << 32); }

}  // namespace

// Record: kind u8, flags u8 (bit 0 tracking lost), sensor count u8, reserved u8, sequence u32,
// tick u64, host time ns i64, glove time µs u64, reserved u64 (= 40 bytes), then 22 bytes per sensor
// in the wire's sensor block layout (PROTOCOL.md).
void encode_glove_record(const GloveLogRecord& r, std::vector<uint8_t>& out) {
  const GloveFrame& f = r.frame;
  const uint8_t count = r.kind == GloveLogKind::kFrame ? f.sensor_count : 0;
  out.push_back(static_cast<uint8_t>(r.kind));
  out.push_back(r.tracking_lost ? 1 : 0);
  out.push_back(count);
  out.push_back(0);
  put_u32(out, r.kind == GloveLogKind::kFrame ? f.sequence : 0);
  put_u64(out, r.tick);
  put_u64(out, static_cast<uint64_t>(r.kind == GloveLogKind::kFrame ? f.host_time_ns : 0));
  put_u64(out, r.kind == GloveLogKind::kFrame ? f.glove_time_us : 0);
  put_u64(out, 0);
  for (size_t i = 0; i < count; ++i) {
    const RawSensorSample& s = f.sensors[i];
    gw_sensor w{};
    w.id = s.sensor_id;
    w.status = s.status;
    for (size_t k = 0; k < 3; ++k) {
      w.acc[k] = s.acc[k];
      w.gyr[k] = s.gyr[k];
      w.mag[k] = s.mag[k];
    }
    w.temp = s.temp;
    uint8_t b[GW_SENSOR_BYTES];
    gw_encode_sensor(b, &w);
    out.insert(out.end(), b, b + GW_SENSOR_BYTES);
  }
}

size_t decode_glove_record(const uint8_t* p, size_t n, GloveLogRecord& r) {
  if (n < kGloveLogRecordFixedBytes) return 0;
  const uint8_t kind = p[0];
  const uint8_t count = p[2];
  if (kind < 1 || kind > 3 || count > kMaxSensors || (kind != 1 && count != 0) || (p[1] & ~1u) != 0)
    throw InputError("not a glove log record (kind " + std::to_string(kind) + ", " + std::to_string(count) +
                     " sensors)");
  const size_t total = kGloveLogRecordFixedBytes + GW_SENSOR_BYTES * count;
  if (n < total) return 0;
  r = GloveLogRecord{};
  r.kind = static_cast<GloveLogKind>(kind);
  r.tracking_lost = (p[1] & 1u) != 0;
  r.frame.sensor_count = count;
  r.frame.sequence = get_u32(p + 4);
  r.tick = get_u64(p + 8);
  r.frame.host_time_ns = static_cast<int64_t>(get_u64(p + 16));
  r.frame.glove_time_us = get_u64(p + 24);
  const uint8_t* s = p + kGloveLogRecordFixedBytes;
  for (size_t i = 0; i < count; ++i, s += GW_SENSOR_BYTES) {
    RawSensorSample& d = r.frame.sensors[i];
    d.sensor_id = s[0];
    d.status = s[1];
    for (size_t k = 0; k < 3; ++k) {
      d.acc[k] = static_cast<int16_t>(get_u16(s + 2 + 2 * k));
      d.gyr[k] = static_cast<int16_t>(get_u16(s + 8 + 2 * k));
      d.mag[k] = static_cast<int16_t>(get_u16(s + 16 + 2 * k));
    }
    d.temp = static_cast<int16_t>(get_u16(s + 14));
  }
  return total;
}

// Header: magic[8], version u32, header bytes u32, loop rate f64, record fixed bytes u32,
// sensor block bytes u32, source (64 bytes, NUL-padded) = 96 bytes (version 1); version 2 adds the
// range codes acc u8, gyro u8, mag u8 (SET_RANGES codes) and flags u8 (bit 0: ranges known) = 100 bytes.
GloveLogWriter::GloveLogWriter(const std::filesystem::path& path, const GloveLogHeader& h) : path_(path) {
  f_ = std::fopen(path.c_str(), "wb");
  if (!f_) throw RuntimeFailure("cannot write " + path.string() + ": " + std::strerror(errno));
  std::vector<uint8_t> b(kGloveLogMagic, kGloveLogMagic + 8);
  put_u32(b, kGloveLogVersion);
  put_u32(b, kGloveLogHeaderBytes);
  uint64_t rate_bits = 0;
  std::memcpy(&rate_bits, &h.loop_rate_hz, sizeof rate_bits);
  put_u64(b, rate_bits);
  put_u32(b, kGloveLogRecordFixedBytes);
  put_u32(b, GW_SENSOR_BYTES);
  std::string src = h.source.substr(0, 63);
  src.resize(64, '\0');
  b.insert(b.end(), src.begin(), src.end());
  b.resize(kGloveLogHeaderBytes, 0);
  buf_ = std::move(b);
  set_ranges(std::nullopt);
}

void GloveLogWriter::set_ranges(const std::optional<SensorRanges>& r) {
  if (buf_.size() < kGloveLogHeaderBytes) return;  // flushed already: the header keeps what it had
  uint8_t* p = buf_.data() + kGloveLogHeaderBytesV1;
  p[0] = r ? static_cast<uint8_t>(r->acc) : 0;
  p[1] = r ? static_cast<uint8_t>(r->gyro) : 0;
  p[2] = r ? static_cast<uint8_t>(r->mag) : 0;
  p[3] = r ? 1 : 0;
}

GloveLogWriter::~GloveLogWriter() {
  try {
    close();
  } catch (...) {  // a destructor must not throw; close() explicitly to see the error
  }
}

void GloveLogWriter::write(const GloveLogRecord& r) {
  encode_glove_record(r, buf_);
  if (buf_.size() >= (1u << 16)) {
    if (std::fwrite(buf_.data(), 1, buf_.size(), f_) != buf_.size())
      throw RuntimeFailure("write failed: " + path_.string());
    buf_.clear();
  }
}

void GloveLogWriter::close() {
  if (!f_) return;
  const bool ok = std::fwrite(buf_.data(), 1, buf_.size(), f_) == buf_.size();
  buf_.clear();
  const bool closed = std::fclose(f_) == 0;
  f_ = nullptr;
  if (!ok || !closed) throw RuntimeFailure("write failed: " + path_.string());
}

GloveLog read_glove_log(const std::filesystem::path& path, bool* truncated) {
  // A regular file of at most the recording cap (a directory, /dev/zero or a FIFO is refused), read in
  // fixed chunks: memory grows with the records decoded, never with a length field read from the file.
  const std::string name = path.string();
  const std::uint64_t size = check_input_file(name, "glove log", kMaxRecordingFileBytes);
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw InputError(SourceLocation{name, 0, 0}, std::string("cannot open glove log: ") + std::strerror(errno));
  std::vector<uint8_t> b;      // unread bytes: at most one chunk plus one partial record
  std::uint64_t consumed = 0;  // file offset of b[0]
  bool eof = false;
  // Reads more bytes until b holds at least `need` (or the file ends); false at the end of the file.
  auto fill = [&](std::size_t need) {
    constexpr std::size_t kChunkBytes = 1 << 16;
    while (b.size() < need && !eof) {
      const std::size_t old = b.size();
      b.resize(old + kChunkBytes);
      const std::size_t got = std::fread(b.data() + old, 1, kChunkBytes, f.get());
      b.resize(old + got);
      if (got == 0) {
        if (std::ferror(f.get()))
          throw InputError(SourceLocation{name, 0, 0}, std::string("cannot read glove log: ") + std::strerror(errno));
        eof = true;
      }
    }
    return b.size() >= need;
  };
  if (!fill(kGloveLogHeaderBytesV1) || std::memcmp(b.data(), kGloveLogMagic, 8) != 0)
    throw InputError(name + ": not a hapticd glove log (no HGLOVERW header)");
  const uint32_t version = get_u32(b.data() + 8);
  if (version != 1 && version != 2)
    throw InputError(name + ": glove log version " + std::to_string(version) + " (this build reads 1 and 2)");
  const size_t min_header = version == 1 ? kGloveLogHeaderBytesV1 : kGloveLogHeaderBytes;
  const uint32_t header_bytes = get_u32(b.data() + 12);
  if (header_bytes < min_header || header_bytes > size || !fill(min_header))
    throw InputError(name + ": bad glove log header size (" + std::to_string(header_bytes) + " bytes)");
  GloveLog log;
  log.version = version;
  if (version >= 2 && (b[kGloveLogHeaderBytesV1 + 3] & 1u) != 0) {
    const uint8_t* c = b.data() + kGloveLogHeaderBytesV1;
    if (c[0] > 3 || c[1] > 3 || c[2] > 7)
      throw InputError(name + ": glove log header: impossible range codes " + std::to_string(c[0]) + ", " +
                       std::to_string(c[1]) + ", " + std::to_string(c[2]));
    log.ranges = SensorRanges{static_cast<AccRange>(c[0]), static_cast<GyroRange>(c[1]), static_cast<MagGain>(c[2])};
  }
  const uint64_t rate_bits = get_u64(b.data() + 16);
  std::memcpy(&log.header.loop_rate_hz, &rate_bits, sizeof rate_bits);
  log.header.source.assign(reinterpret_cast<const char*>(b.data() + 32),
                           strnlen(reinterpret_cast<const char*>(b.data() + 32), 64));
  // skip the header (a later version may make it longer than ours), chunk by chunk
  for (std::uint64_t skip = header_bytes; skip > 0;) {
    if (b.empty() && !fill(1)) break;
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(skip, b.size()));
    b.erase(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(n));
    consumed += n;
    skip -= n;
  }
  if (truncated) *truncated = false;
  std::size_t at = 0;  // next record in b
  constexpr std::size_t kMaxRecordBytes = kGloveLogRecordFixedBytes + GW_SENSOR_BYTES * std::size_t{kMaxSensors};
  for (;;) {
    if (b.size() - at < kMaxRecordBytes && !eof) {
      b.erase(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(at));  // keep the unread tail only
      consumed += at;
      at = 0;
      fill(kMaxRecordBytes);
    }
    if (at == b.size()) break;
    GloveLogRecord r;
    size_t used = 0;
    try {
      used = decode_glove_record(b.data() + at, b.size() - at, r);
    } catch (const InputError& e) {
      throw InputError(name + ": byte " + std::to_string(consumed + at) + ": " + e.what());
    }
    if (used == 0) {
      if (truncated) *truncated = true;
      break;
    }
    log.records.push_back(r);
    at += used;
  }
  return log;
}

void write_glove_csv(const GloveLog& log, const std::filesystem::path& out) {
  std::ofstream o(out);
  if (!o) throw RuntimeFailure("cannot write " + out.string());
  o << "tick,host_time_ns,glove_time_us,sequence,tracking_lost,sensor_id,status,acc_x,acc_y,acc_z,"
       "gyr_x,gyr_y,gyr_z,temp,mag_x,mag_y,mag_z\n";
  bool lost = false;
  for (const GloveLogRecord& r : log.records) {
    if (r.kind == GloveLogKind::kTracking) {
      lost = r.tracking_lost;
      continue;
    }
    const GloveFrame& f = r.frame;
    for (size_t i = 0; i < f.sensor_count; ++i) {
      const RawSensorSample& s = f.sensors[i];
      o << r.tick << ',' << f.host_time_ns << ',' << f.glove_time_us << ',' << f.sequence << ',' << (lost ? 1 : 0)
        << ',' << int{s.sensor_id} << ',' << int{s.status} << ',' << s.acc[0] << ',' << s.acc[1] << ',' << s.acc[2]
        << ',' << s.gyr[0] << ',' << s.gyr[1] << ',' << s.gyr[2] << ',' << s.temp << ',' << s.mag[0] << ',' << s.mag[1]
        << ',' << s.mag[2] << '\n';
    }
  }
  if (!o) throw RuntimeFailure("write failed: " + out.string());
}

}  // namespace hapticd::glove
