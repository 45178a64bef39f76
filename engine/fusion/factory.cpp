#include "engine/fusion/factory.h"

#include "engine/core/error.h"
#include "engine/fusion/ekf.h"
#include "engine/fusion/gn_cf.h"
#include "engine/fusion/madgwick.h"
#include "engine/fusion/robust.h"

namespace hapticd::fusion {

std::vector<std::string> filter_names() { return {"gn-cf", "madgwick", "ekf", "robust"}; }

namespace {
template <class P>
std::vector<std::string> help_of() {
  P p;
  std::vector<std::string> out;
  for (const ParamDef& d : p.defs()) out.push_back(std::string(d.key) + ": " + d.help);
  return out;
}
[[noreturn]] void unknown(std::string_view name) {
  std::string valid;
  for (const auto& n : filter_names()) valid += (valid.empty() ? "" : ", ") + n;
  throw InputError("unknown filter '" + std::string(name) + "'; valid filters: " + valid);
}
}  // namespace

std::unique_ptr<OrientationFilter> make_filter(std::string_view name, const ParamMap& params, double nominal_dt_s) {
  if (name == "gn-cf") {
    GnCfParams p;
    apply_params(name, p.defs(), params);
    return std::make_unique<GnCfFilter>(p, nominal_dt_s);
  }
  if (name == "madgwick") {
    MadgwickParams p;
    apply_params(name, p.defs(), params);
    return std::make_unique<MadgwickFilter>(p, nominal_dt_s);
  }
  if (name == "ekf") {
    EkfParams p;
    apply_params(name, p.defs(), params);
    return std::make_unique<EkfFilter>(p, nominal_dt_s);
  }
  if (name == "robust") {
    RobustParams p;
    apply_params(name, p.defs(), params);
    return std::make_unique<RobustFilter>(p, nominal_dt_s);
  }
  unknown(name);
}

std::vector<std::string> filter_param_help(std::string_view name) {
  if (name == "gn-cf") return help_of<GnCfParams>();
  if (name == "madgwick") return help_of<MadgwickParams>();
  if (name == "ekf") return help_of<EkfParams>();
  if (name == "robust") return help_of<RobustParams>();
  unknown(name);
}

}  // namespace hapticd::fusion
