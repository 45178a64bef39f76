// The per-tick binary log (ticks.bin, timing.bin) and its CSV export. Format "hapticd-log/1":
//   bytes 0..7    magic "HAPTLOG\0"
//   bytes 8..11   uint32 LE  format version (1)
//   bytes 12..15  uint32 LE  N = length of the JSON header, a multiple of 8 (space-padded)
//   bytes 16..    JSON header: {"format":"hapticd-log/1","log":"ticks","rate_hz":1000,
//                   "columns":[{"name":"t_s","unit":"s","description":"..."}, ...]}
//   then          rows: one float64 LE per column, row after row, no padding
// The row count is (file size − 16 − N) / (8 · columns); a trailing partial row (crash) is ignored.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace hapticd::record {

struct LogColumn {
  std::string name;
  std::string unit;
  std::string description;
};

struct LogHeader {
  std::string log;  // "ticks" or "timing"
  double rate_hz = 0.0;
  std::vector<LogColumn> columns;
};

// Streams rows into NAME.bin and NAME.csv (same content; the CSV has one header line of names).
class LogWriter {
 public:
  LogWriter(const std::filesystem::path& bin_path, const std::filesystem::path& csv_path, const LogHeader& header);
  ~LogWriter();
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;

  void write_row(const double* values);  // values[columns]; writer thread only
  void close();                          // flushes; throws RuntimeFailure on an I/O error
  std::uint64_t rows() const { return rows_; }

 private:
  std::FILE* bin_ = nullptr;
  std::FILE* csv_ = nullptr;
  std::size_t width_ = 0;
  std::uint64_t rows_ = 0;
  std::vector<char> line_;
};

// A whole log in memory, row-major.
struct Log {
  LogHeader header;
  std::uint64_t rows = 0;
  std::vector<double> values;  // rows × columns

  int column_index(const std::string& name) const;            // -1 when absent
  std::vector<double> column(const std::string& name) const;  // empty when absent
};

Log read_log(const std::filesystem::path& bin_path);  // throws InputError on a malformed file

}  // namespace hapticd::record
