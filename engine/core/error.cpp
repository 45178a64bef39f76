#include "engine/core/error.h"

#include <sstream>

namespace hapticd {

std::string SourceLocation::str() const {
  std::ostringstream s;
  s << (file.empty() ? "<input>" : file);
  if (line > 0) {
    s << ':' << line;
    if (column > 0) s << ':' << column;
  }
  return s.str();
}

InputError::InputError(SourceLocation where, const std::string& what)
    : std::runtime_error(where.str() + ": " + what), where_(std::move(where)) {}

InputError::InputError(const std::string& what) : std::runtime_error(what) {}

}  // namespace hapticd
