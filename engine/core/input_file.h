// Opening a user's input file without trusting it: only a regular file (after symlinks are followed, so
// /dev/zero, a FIFO, a directory or /proc are refused before anything is read), at most a documented
// size, read with bounded memory. Every refusal is an InputError (exit 2) naming the file and the reason.
// Used by every reader of user input (scene, mesh, fuse CSV, glove.raw, calibration files).
#pragma once

#include <cstdint>
#include <string>

namespace hapticd {

// Documented caps (README "Limits"). A file over its cap is refused, never read.
inline constexpr std::uint64_t kMiB = 1024ULL * 1024ULL;
inline constexpr std::uint64_t kMaxSceneFileBytes = 64 * kMiB;             // scene YAML
inline constexpr std::uint64_t kMaxMeshFileBytes = 512 * kMiB;             // OBJ / STL (2 M triangles fit)
inline constexpr std::uint64_t kMaxCsvFileBytes = 1024 * kMiB;             // fuse CSV logs
inline constexpr std::uint64_t kMaxSmallFileBytes = 16 * kMiB;             // calibration files, JSON, manifests
inline constexpr std::uint64_t kMaxRecordingFileBytes = 64 * 1024 * kMiB;  // glove.raw (streamed, not slurped)

// Checks that `path` names a regular file of at most max_bytes and returns its size in bytes. `what`
// names the input in the message ("scene file", "mesh"). Throws InputError otherwise. Opens nothing,
// so it never blocks (a FIFO is refused by its type).
std::uint64_t check_input_file(const std::string& path, const char* what, std::uint64_t max_bytes);

// Reads the whole regular file `path` (checked as above) into a string. The file is opened non-blocking
// and checked again through its descriptor, so a path swapped for a FIFO in between is refused too; it
// reads at most max_bytes (a file that grows past its cap while read is refused).
std::string read_input_file(const std::string& path, const char* what, std::uint64_t max_bytes);

// "12.5 MiB": a byte count for messages.
std::string describe_bytes(std::uint64_t bytes);

}  // namespace hapticd
