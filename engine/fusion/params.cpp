#include "engine/fusion/params.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "engine/core/error.h"

namespace hapticd::fusion {

namespace {
std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
}  // namespace

std::string param_error(std::string_view filter, const std::vector<ParamDecl>& decls, const std::string& key,
                        double value) {
  for (const ParamDecl& d : decls) {
    if (key != d.key) continue;
    if (!std::isfinite(value)) return "parameter " + key + " of filter " + std::string(filter) + " must be finite";
    if (value < d.min || value > d.max) {
      const std::string range = d.max == kUnbounded ? "≥ " + num(d.min) : "in [" + num(d.min) + ", " + num(d.max) + "]";
      return "parameter " + key + " of filter " + std::string(filter) + " must be " + range +
             (d.unit.empty() ? "" : " " + d.unit) + ", got " + num(value);
    }
    return "";
  }
  std::string valid;
  for (const ParamDecl& d : decls) valid += (valid.empty() ? "" : ", ") + d.key;
  return "unknown parameter '" + key + "' for filter " + std::string(filter) +
         "; valid keys: " + (valid.empty() ? "(none)" : valid);
}

void throw_param_error(const std::string& message) { throw InputError(message); }

std::pair<std::string, double> parse_param(std::string_view kv) {
  const auto eq = kv.find('=');
  if (eq == std::string_view::npos || eq == 0) throw InputError("parameter '" + std::string(kv) + "' is not KEY=VALUE");
  const std::string key(kv.substr(0, eq));
  const std::string val(kv.substr(eq + 1));
  char* end = nullptr;
  const double v = std::strtod(val.c_str(), &end);
  if (val.empty() || end != val.c_str() + val.size() || !std::isfinite(v))
    throw InputError("parameter " + key + ": '" + val + "' is not a finite number");
  return {key, v};
}

}  // namespace hapticd::fusion
