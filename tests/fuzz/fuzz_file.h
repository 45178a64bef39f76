// For fuzz targets whose parser takes a path (read_glove_log, read_imu_log): the input's bytes are
// written to one scratch file per process, rewritten for every input, so the reader is fuzzed exactly as
// a user's file reaches it (through the input_file guard). The file is removed when the process exits.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace hapticd::fuzz {

class ScratchFile {
 public:
  // suffix: the file name's ending (".csv", ".raw"): some readers pick a format by it.
  explicit ScratchFile(const char* suffix)
      : path_((scratch_dir() / ("hapticd-fuzz-" + std::to_string(::getpid()) + suffix)).string()) {}
  ~ScratchFile() { std::remove(path_.c_str()); }
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;

  // Replaces the file's contents with data; aborts when the file cannot be written (the run is void).
  const std::string& write(const uint8_t* data, size_t size) const {
    std::FILE* f = std::fopen(path_.c_str(), "wb");
    if (f == nullptr || std::fwrite(data, 1, size, f) != size || std::fclose(f) != 0) std::abort();
    return path_;
  }

 private:
  // /dev/shm when there is one (tmpfs: no disk I/O per input), else the system's temporary directory.
  static std::filesystem::path scratch_dir() {
    std::error_code ec;
    if (std::filesystem::is_directory("/dev/shm", ec)) return "/dev/shm";
    return std::filesystem::temp_directory_path();
  }
  std::string path_;
};

}  // namespace hapticd::fuzz
