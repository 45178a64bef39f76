#include "engine/record/log_file.h"

#include <nlohmann/json.hpp>

#include <array>
#include <bit>
#include <charconv>
#include <cstring>

#include "engine/core/error.h"
#include "engine/core/input_file.h"

namespace hapticd::record {

static_assert(std::endian::native == std::endian::little, "the log is little-endian; add byte swapping here");

namespace {
constexpr char kMagic[8] = {'H', 'A', 'P', 'T', 'L', 'O', 'G', '\0'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kPrefix_B = 16;

std::FILE* open_or_throw(const std::filesystem::path& p) {
  std::FILE* f = std::fopen(p.c_str(), "wb");
  if (f == nullptr) throw RuntimeFailure("cannot write " + p.string() + ": " + std::strerror(errno));
  std::setvbuf(f, nullptr, _IOFBF, 1 << 20);
  return f;
}
}  // namespace

LogWriter::LogWriter(const std::filesystem::path& bin_path, const std::filesystem::path& csv_path, const LogHeader& h)
    : width_(h.columns.size()) {
  nlohmann::ordered_json j;
  j["format"] = "hapticd-log/1";
  j["log"] = h.log;
  j["rate_hz"] = h.rate_hz;
  j["columns"] = nlohmann::ordered_json::array();
  for (const LogColumn& c : h.columns)
    j["columns"].push_back({{"name", c.name}, {"unit", c.unit}, {"description", c.description}});
  std::string text = j.dump();
  text.resize((text.size() + 7) / 8 * 8, ' ');

  bin_ = open_or_throw(bin_path);
  csv_ = open_or_throw(csv_path);
  const auto n = static_cast<std::uint32_t>(text.size());
  std::fwrite(kMagic, 1, sizeof kMagic, bin_);
  std::fwrite(&kVersion, sizeof kVersion, 1, bin_);
  std::fwrite(&n, sizeof n, 1, bin_);
  std::fwrite(text.data(), 1, text.size(), bin_);

  for (std::size_t i = 0; i < h.columns.size(); ++i) {
    if (i) std::fputc(',', csv_);
    std::fputs(h.columns[i].name.c_str(), csv_);
  }
  std::fputc('\n', csv_);
  line_.resize(width_ * 32 + 2);
}

LogWriter::~LogWriter() {
  if (bin_) std::fclose(bin_);
  if (csv_) std::fclose(csv_);
}

void LogWriter::write_row(const double* v) {
  std::fwrite(v, sizeof(double), width_, bin_);
  // shortest text that reads back to the same double
  char* p = line_.data();
  char* const end = line_.data() + line_.size();
  for (std::size_t i = 0; i < width_; ++i) {
    if (i) *p++ = ',';
    p = std::to_chars(p, end, v[i]).ptr;
  }
  *p++ = '\n';
  std::fwrite(line_.data(), 1, static_cast<std::size_t>(p - line_.data()), csv_);
  ++rows_;
}

void LogWriter::close() {
  bool ok = true;
  for (std::FILE** f : {&bin_, &csv_}) {
    if (*f == nullptr) continue;
    ok = std::fflush(*f) == 0 && !std::ferror(*f) && ok;
    ok = std::fclose(*f) == 0 && ok;
    *f = nullptr;
  }
  if (!ok) throw RuntimeFailure("writing the run log failed");
}

int Log::column_index(const std::string& name) const {
  for (std::size_t i = 0; i < header.columns.size(); ++i)
    if (header.columns[i].name == name) return static_cast<int>(i);
  return -1;
}

std::vector<double> Log::column(const std::string& name) const {
  const int c = column_index(name);
  if (c < 0) return {};
  const std::size_t w = header.columns.size();
  std::vector<double> out(rows);
  for (std::uint64_t r = 0; r < rows; ++r) out[r] = values[r * w + static_cast<std::size_t>(c)];
  return out;
}

Log read_log(const std::filesystem::path& path) {
  // a regular file of at most the recording cap (a directory, /dev/zero or a FIFO is refused)
  const std::string bytes = read_input_file(path.string(), "recorded log", kMaxRecordingFileBytes);
  auto bad = [&](const std::string& why) { return InputError(path.string() + ": not a hapticd log (" + why + ")"); };
  if (bytes.size() < kPrefix_B || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) throw bad("bad magic");
  std::uint32_t version = 0, n = 0;
  std::memcpy(&version, bytes.data() + 8, 4);
  std::memcpy(&n, bytes.data() + 12, 4);
  if (version != kVersion) throw bad("version " + std::to_string(version));
  if (bytes.size() < kPrefix_B + n) throw bad("truncated header");
  Log log;
  try {
    const auto j = nlohmann::json::parse(bytes.substr(kPrefix_B, n));
    log.header.log = j.value("log", "");
    log.header.rate_hz = j.value("rate_hz", 0.0);
    for (const auto& c : j.at("columns"))
      log.header.columns.push_back({c.at("name").get<std::string>(), c.value("unit", ""), c.value("description", "")});
  } catch (const nlohmann::json::exception& e) {
    throw bad(e.what());
  }
  const std::size_t w = log.header.columns.size();
  if (w == 0) throw bad("no columns");
  const std::size_t data_B = bytes.size() - kPrefix_B - n;
  log.rows = data_B / (8 * w);
  log.values.resize(log.rows * w);
  std::memcpy(log.values.data(), bytes.data() + kPrefix_B + n, log.rows * w * 8);
  return log;
}

}  // namespace hapticd::record
