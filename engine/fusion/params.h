// KEY=VALUE parameters of the filters: one table per filter maps a key to a field of its Params.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace hapticd::fusion {

using ParamMap = std::map<std::string, double>;

struct ParamDef {
  const char* key;
  double* value;      // field of a Params struct
  const char* help;   // meaning, unit and default
};

// Sets the fields named in kv; an unknown key throws InputError listing the valid keys of `filter`.
void apply_params(std::string_view filter, const std::vector<ParamDef>& defs, const ParamMap& kv);

// "KEY=VALUE" → (key, value); throws InputError on a malformed pair or a non-numeric value.
std::pair<std::string, double> parse_param(std::string_view kv);

}  // namespace hapticd::fusion
