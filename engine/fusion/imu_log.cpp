#include "engine/fusion/imu_log.h"

#include <zlib.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string_view>
#include <unordered_map>

#include "engine/core/error.h"
#include "engine/core/input_file.h"

namespace hapticd::fusion {

namespace {

struct GzCloser {
  void operator()(gzFile_s* f) const { gzclose(f); }
};

// gzread reads plain files too, so one reader serves .csv and .csv.gz. Bounded: a line longer than
// kMaxLineBytes or more than kMaxCsvFileBytes of text in all (a gzip bomb) is refused, never buffered.
class LineReader {
 public:
  static constexpr std::size_t kMaxLineBytes = 64 * 1024;

  explicit LineReader(const std::string& path) : path_(path) {
    check_input_file(path, "input log", kMaxCsvFileBytes);  // regular file: /dev/zero, a FIFO are refused
    f_.reset(gzopen(path.c_str(), "rb"));
    if (!f_)
      throw InputError(SourceLocation{path, 0, 0}, std::string("cannot open input log: ") + std::strerror(errno));
  }
  // `lineno` is the number the line will have, for messages.
  bool next(std::string& line, int lineno) {
    line.clear();
    char buf[4096];
    while (gzgets(f_.get(), buf, sizeof buf) != nullptr) {
      const std::size_t n = std::strlen(buf);
      total_ += n;
      if (total_ > kMaxCsvFileBytes)
        throw InputError(SourceLocation{path_, lineno, 0},
                         "input log holds more than " + describe_bytes(kMaxCsvFileBytes) + " of text (the limit)");
      line.append(buf, n);
      if (!line.empty() && line.back() == '\n') break;
      if (line.size() > kMaxLineBytes)
        throw InputError(SourceLocation{path_, lineno, 0},
                         "line longer than " + describe_bytes(kMaxLineBytes) + " (the limit; not a CSV log?)");
    }
    int err = Z_OK;
    const char* msg = gzerror(f_.get(), &err);
    if (err != Z_OK && err != Z_STREAM_END)
      throw InputError(SourceLocation{path_, lineno, 0}, std::string("cannot read input log: ") + msg);
    if (line.empty()) return false;
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
    return true;
  }

 private:
  std::string path_;
  std::unique_ptr<gzFile_s, GzCloser> f_;
  std::uint64_t total_ = 0;
};

void split(std::string_view s, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t start = 0;
  while (true) {
    const auto c = s.find(',', start);
    out.push_back(s.substr(start, c == std::string_view::npos ? std::string_view::npos : c - start));
    if (c == std::string_view::npos) break;
    start = c + 1;
  }
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

ImuLog read_imu_log(const std::string& path) {
  LineReader in(path);
  std::string line;
  int lineno = 0;
  auto where = [&](int col = 0) { return SourceLocation{path, lineno, col}; };
  // header (skip blank lines before it)
  do {
    if (!in.next(line, lineno + 1)) throw InputError(SourceLocation{path, lineno, 0}, "empty file: no header line");
    ++lineno;
    // a UTF-8 byte order mark (spreadsheets write one) is not part of the first column's name
    if (lineno == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
  } while (trim(line).empty());
  std::vector<std::string_view> cells;
  split(line, cells);
  std::unordered_map<std::string_view, std::size_t> column_of;  // a name given twice would be read from either
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const std::string_view name = trim(cells[i]);
    if (name.empty()) continue;
    if (const auto [it, fresh] = column_of.emplace(name, i); !fresh)
      throw InputError(where(static_cast<int>(i) + 1), "duplicate column '" + std::string(name) + "' (also column " +
                                                           std::to_string(it->second + 1) + ")");
  }
  auto find = [&](std::string_view name) -> int {
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (trim(cells[i]) == name) return static_cast<int>(i);
    return -1;
  };
  const char* required[] = {"t", "gyr_x", "gyr_y", "gyr_z", "acc_x", "acc_y", "acc_z"};
  int c_req[7];
  for (int i = 0; i < 7; ++i) {
    c_req[i] = find(required[i]);
    if (c_req[i] < 0) throw InputError(where(), std::string("missing column '") + required[i] + "'");
  }
  const int c_mag[3] = {find("mag_x"), find("mag_y"), find("mag_z")};
  const int c_ref[4] = {find("ref_qw"), find("ref_qx"), find("ref_qy"), find("ref_qz")};
  const int c_mov = find("movement");
  ImuLog log;
  const int n_mag = (c_mag[0] >= 0) + (c_mag[1] >= 0) + (c_mag[2] >= 0);
  const int n_ref = (c_ref[0] >= 0) + (c_ref[1] >= 0) + (c_ref[2] >= 0) + (c_ref[3] >= 0);
  if (n_mag != 0 && n_mag != 3) throw InputError(where(), "magnetometer needs all of mag_x, mag_y, mag_z");
  if (n_ref != 0 && n_ref != 4) throw InputError(where(), "reference needs all of ref_qw, ref_qx, ref_qy, ref_qz");
  log.has_mag_column = n_mag == 3;
  log.has_ref_column = n_ref == 4;
  const std::size_t ncols = cells.size();

  auto number = [&](const std::vector<std::string_view>& row, int c, const char* what) -> double {
    const std::string cell(trim(row[static_cast<std::size_t>(c)]));
    char* end = nullptr;
    const double v = std::strtod(cell.c_str(), &end);
    if (cell.empty() || end != cell.c_str() + cell.size())
      throw InputError(where(c + 1), std::string("column ") + what + ": '" + cell + "' is not a number");
    if (!std::isfinite(v))
      throw InputError(where(c + 1), std::string("column ") + what + ": non-finite value '" + cell + "'");
    return v;
  };
  auto empty_cell = [&](const std::vector<std::string_view>& row, int c) {
    return trim(row[static_cast<std::size_t>(c)]).empty();
  };

  while (in.next(line, lineno + 1)) {
    ++lineno;
    if (trim(line).empty()) continue;
    split(line, cells);
    if (cells.size() != ncols)
      throw InputError(where(), "expected " + std::to_string(ncols) + " cells, found " + std::to_string(cells.size()));
    double v[7];
    for (int i = 0; i < 7; ++i) v[i] = number(cells, c_req[i], required[i]);
    if (!log.t_s.empty() && !(v[0] > log.t_s.back()))
      throw InputError(where(c_req[0] + 1), "time does not increase (" + std::to_string(v[0]) + " after " +
                                                std::to_string(log.t_s.back()) + ")");
    log.t_s.push_back(v[0]);
    log.gyr_rad_s.emplace_back(v[1], v[2], v[3]);
    log.acc_m_s2.emplace_back(v[4], v[5], v[6]);
    Vec3 m = Vec3::Zero();
    char hm = 0;
    if (log.has_mag_column) {
      const int ne = empty_cell(cells, c_mag[0]) + empty_cell(cells, c_mag[1]) + empty_cell(cells, c_mag[2]);
      if (ne == 0) {
        m = Vec3(number(cells, c_mag[0], "mag_x"), number(cells, c_mag[1], "mag_y"), number(cells, c_mag[2], "mag_z"));
        hm = 1;
      } else if (ne != 3) {
        throw InputError(where(), "magnetometer cells must be all present or all empty");
      }
    }
    log.mag_uT.push_back(m);
    log.has_mag.push_back(hm);
    Quat r = Quat::Identity();
    char hr = 0;
    if (log.has_ref_column) {
      int ne = 0;
      for (int c : c_ref) ne += empty_cell(cells, c);
      if (ne == 0) {
        r = Quat(number(cells, c_ref[0], "ref_qw"), number(cells, c_ref[1], "ref_qx"),
                 number(cells, c_ref[2], "ref_qy"), number(cells, c_ref[3], "ref_qz"));
        if (r.norm() < 0.5) throw InputError(where(c_ref[0] + 1), "reference quaternion is not unit");
        hr = 1;
      } else if (ne != 4) {
        throw InputError(where(), "reference cells must be all present or all empty");
      }
    }
    log.ref_q_WS.push_back(r);
    log.has_ref.push_back(hr);
    char moving = 1;
    if (c_mov >= 0) {
      const double mv = number(cells, c_mov, "movement");
      if (mv != 0.0 && mv != 1.0)
        throw InputError(where(c_mov + 1), "column movement: expected 0 or 1, got '" +
                                               std::string(trim(cells[static_cast<std::size_t>(c_mov)])) + "'");
      moving = static_cast<char>(mv == 1.0);
    }
    log.movement.push_back(moving);
  }
  if (log.t_s.empty()) throw InputError(SourceLocation{path, lineno, 0}, "no data rows after the header");
  if (log.t_s.size() < 2)
    throw InputError(SourceLocation{path, lineno, 0}, "too short: at least 2 data rows are needed");
  return log;
}

}  // namespace hapticd::fusion
