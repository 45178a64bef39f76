// The raw glove log (DIR/glove.raw, README.md in this folder): every frame the loop took from the
// glove driver, with the tick that took it, plus the tick's tracking-lost changes. Lossless: each
// frame keeps its sequence, glove time, host receive time and every sensor's raw counts and status.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/glove_frame.h"
#include "engine/core/sensor_units.h"

namespace hapticd::glove {

inline constexpr char kGloveLogMagic[8] = {'H', 'G', 'L', 'O', 'V', 'E', 'R', 'W'};
inline constexpr uint32_t kGloveLogVersion = 2;  // 2: the header records the sensor ranges; 1 still reads
inline constexpr size_t kGloveLogHeaderBytesV1 = 96;
inline constexpr size_t kGloveLogHeaderBytes = 100;
inline constexpr size_t kGloveLogRecordFixedBytes = 40;

struct GloveLogHeader {
  double loop_rate_hz = 0.0;  // the recording run's tick rate (replay maps ticks through it)
  std::string source;         // the recorded driver's describe(), at most 63 bytes kept
};

enum class GloveLogKind : uint8_t { kFrame = 1, kTracking = 2, kEnd = 3 };  // kEnd: tick = ticks recorded

struct GloveLogRecord {
  GloveLogKind kind = GloveLogKind::kFrame;
  bool tracking_lost = false;  // kTracking: the new state from this tick on
  uint64_t tick = 0;           // the loop tick (read() call) that took the frame / saw the change
  GloveFrame frame;            // kFrame only
};

// Encodes one record into out (appends); decodes one from p (n bytes available); returns bytes used,
// 0 when more bytes are needed, throws InputError on a malformed record.
void encode_glove_record(const GloveLogRecord& r, std::vector<uint8_t>& out);
size_t decode_glove_record(const uint8_t* p, size_t n, GloveLogRecord& r);

class GloveLogWriter {
 public:
  // Creates (truncates) path and writes the header. Throws RuntimeFailure.
  GloveLogWriter(const std::filesystem::path& path, const GloveLogHeader& h);
  ~GloveLogWriter();
  GloveLogWriter(const GloveLogWriter&) = delete;
  GloveLogWriter& operator=(const GloveLogWriter&) = delete;
  // The ranges field of the header; call before the first write() (the header is still in the buffer).
  void set_ranges(const std::optional<SensorRanges>& r);
  void write(const GloveLogRecord& r);  // buffered
  void close();                         // flushes; throws RuntimeFailure on a write error

 private:
  std::FILE* f_ = nullptr;
  std::filesystem::path path_;
  std::vector<uint8_t> buf_;
};

struct GloveLog {
  GloveLogHeader header;
  uint32_t version = kGloveLogVersion;  // of the file read
  // From the header (version 2): the ranges the counts are in (the recorded driver's sensor_ranges());
  // nullopt: a version 1 log, or a driver that did not know. Replay then decodes with the fixed ±2 g,
  // ±250 °/s, ±1.3 Ga of version 1. Written with GloveLogWriter::set_ranges.
  std::optional<SensorRanges> ranges;
  std::vector<GloveLogRecord> records;
};

// Reads a whole log. Throws InputError naming the file and byte offset when it is not a glove log or
// is damaged; a record cut short at the end (the run was killed) is dropped with truncated = true.
GloveLog read_glove_log(const std::filesystem::path& path, bool* truncated = nullptr);

// One CSV row per sensor per frame:
// tick,host_time_ns,glove_time_us,sequence,tracking_lost,sensor_id,status,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z,temp,mag_x,mag_y,mag_z
void write_glove_csv(const GloveLog& log, const std::filesystem::path& out);

}  // namespace hapticd::glove
