#include "engine/fusion/params.h"

#include <cmath>
#include <cstdlib>

#include "engine/core/error.h"

namespace hapticd::fusion {

void apply_params(std::string_view filter, const std::vector<ParamDef>& defs, const ParamMap& kv) {
  for (const auto& [key, value] : kv) {
    bool found = false;
    for (const ParamDef& d : defs) {
      if (key == d.key) {
        if (!std::isfinite(value)) throw InputError("parameter " + key + " of filter " + std::string(filter) + " must be finite");
        *d.value = value;
        found = true;
      }
    }
    if (!found) {
      std::string valid;
      for (const ParamDef& d : defs) valid += std::string(valid.empty() ? "" : ", ") + d.key;
      throw InputError("unknown parameter '" + key + "' for filter " + std::string(filter) + "; valid keys: " +
                       (valid.empty() ? "(none)" : valid));
    }
  }
}

std::pair<std::string, double> parse_param(std::string_view kv) {
  const auto eq = kv.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw InputError("parameter '" + std::string(kv) + "' is not KEY=VALUE");
  const std::string key(kv.substr(0, eq));
  const std::string val(kv.substr(eq + 1));
  char* end = nullptr;
  const double v = std::strtod(val.c_str(), &end);
  if (val.empty() || end != val.c_str() + val.size() || !std::isfinite(v))
    throw InputError("parameter " + key + ": '" + val + "' is not a finite number");
  return {key, v};
}

}  // namespace hapticd::fusion
