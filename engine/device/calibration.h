// Per-device calibration file (JSON): each servo's neutral pulse, µs per degree, pulse limits and
// direction; optionally the servo travel and the user's skin law. Format: engine/device/README.md.
#pragma once

#include <string>

#include "engine/device/params.h"

namespace hapticd::device {

// Reads `path` and applies it to p (keys absent from the file keep p's values). Throws InputError
// naming file:line:column for a syntax error and file + key for a bad or unknown key.
void load_calibration_file(const std::string& path, DeviceParams& p);
// The same from text (file_name is used in messages).
void load_calibration_json(const std::string& text, const std::string& file_name, DeviceParams& p);

}  // namespace hapticd::device
