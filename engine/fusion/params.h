// Filter parameters: what a user may set (KEY=VALUE in `hapticd fuse`, `filter.params` in a scene) and
// how each key is declared (unit, default, accepted range, meaning). A filter's Params struct holds the
// defaults (its member initialisers, the only place a default is written); its ParamField table binds a
// key to a member and adds the rest. Setup only: nothing here runs on the hot path.
#pragma once

#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace hapticd::fusion {

using ParamMap = std::map<std::string, double>;

inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();

// One parameter as the registry shows it (the scene reader, `hapticd fuse`, the README table).
struct ParamDecl {
  std::string key;
  std::string unit;  // "s", "rad/s", "°", "°/s", "m/s²"; empty = dimensionless
  double default_value = 0;
  double min = 0, max = 0;  // accepted range, both ends included; max = kUnbounded for none
  std::string help;         // meaning
};

// One row of a filter's parameter table: the key, the Params member it sets, and its declaration.
template <class P>
struct ParamField {
  const char* key;
  double P::*member;
  const char* unit;
  double min, max;
  const char* help;
};

template <class P, std::size_t N>
std::vector<ParamDecl> declare_params(const ParamField<P> (&fields)[N]) {
  const P defaults{};
  std::vector<ParamDecl> out;
  for (const ParamField<P>& f : fields) out.push_back({f.key, f.unit, defaults.*f.member, f.min, f.max, f.help});
  return out;
}

// The InputError message for `key = value` of `filter` (unknown key, not finite, out of range), or "" when
// it is accepted. One wording for every reader of parameters.
std::string param_error(std::string_view filter, const std::vector<ParamDecl>& decls, const std::string& key,
                        double value);

// Params from the defaults and kv; throws InputError (param_error's message) on the first bad entry.
template <class P, std::size_t N>
P make_params(std::string_view filter, const ParamField<P> (&fields)[N], const ParamMap& kv);

// "KEY=VALUE" → (key, value); throws InputError on a malformed pair or a non-numeric value.
std::pair<std::string, double> parse_param(std::string_view kv);

// ---- implementation ----

[[noreturn]] void throw_param_error(const std::string& message);

template <class P, std::size_t N>
P make_params(std::string_view filter, const ParamField<P> (&fields)[N], const ParamMap& kv) {
  P p{};
  if (kv.empty()) return p;
  const std::vector<ParamDecl> decls = declare_params(fields);
  for (const auto& [key, value] : kv) {
    const std::string e = param_error(filter, decls, key, value);
    if (!e.empty()) throw_param_error(e);
    for (const ParamField<P>& f : fields)
      if (key == f.key) p.*f.member = value;
  }
  return p;
}

}  // namespace hapticd::fusion
