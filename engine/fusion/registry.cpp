#include "engine/fusion/registry.h"

#include <sstream>

#include "engine/core/error.h"

namespace hapticd::fusion {

namespace {

// Calls fn(std::type_identity<F>{}) for the filter F at variant index `index` (1-based: 0 is no filter).
template <class Fn, class... F>
void with_filter(FilterList<F...>, std::size_t index, Fn&& fn) {
  std::size_t i = 0;
  (void)((++i == index ? (fn(std::type_identity<F>{}), true) : false) || ...);
}
template <class Fn>
void with_filter(std::size_t index, Fn&& fn) {
  with_filter(FilterTypes{}, index, fn);
}

template <class... F>
std::vector<FilterDecl> make_decls(FilterList<F...>) {
  return {FilterDecl{std::string(F::kName), std::string(F::kSummary), declare_params(F::kParams)}...};
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

std::string_view FilterModel::name() const noexcept {
  std::string_view n;
  with_filter(coeffs.index(), [&](auto f) { n = decltype(f)::type::kName; });
  return n;
}

const std::vector<FilterDecl>& filter_decls() {
  static const std::vector<FilterDecl> decls = make_decls(FilterTypes{});
  return decls;
}

const FilterDecl* find_filter(std::string_view name) noexcept {
  for (const FilterDecl& d : filter_decls())
    if (d.name == name) return &d;
  return nullptr;
}

const ParamDecl* find_param(const FilterDecl& filter, std::string_view key) noexcept {
  for (const ParamDecl& p : filter.params)
    if (p.key == key) return &p;
  return nullptr;
}

std::vector<std::string> filter_names() {
  std::vector<std::string> out;
  for (const FilterDecl& d : filter_decls()) out.push_back(d.name);
  return out;
}

std::string unknown_filter_message(std::string_view name) {
  std::string valid;
  for (const auto& n : filter_names()) valid += (valid.empty() ? "" : ", ") + n;
  return "unknown filter '" + std::string(name) + "'; valid filters: " + valid;
}

std::vector<std::string> filter_param_help(std::string_view name) {
  const FilterDecl* f = find_filter(name);
  if (f == nullptr) throw InputError(unknown_filter_message(name));
  std::vector<std::string> out;
  for (const ParamDecl& p : f->params)
    out.push_back(p.key + ": " + p.help + " (" + (p.unit.empty() ? "" : p.unit + ", ") + num(p.default_value) + ")");
  return out;
}

std::string filter_table_markdown() {
  std::ostringstream s;
  s << "| filter | key | unit | default | range | meaning |\n| --- | --- | --- | --- | --- | --- |\n";
  for (const FilterDecl& f : filter_decls()) {
    bool first = true;
    for (const ParamDecl& p : f.params) {
      const std::string range = p.max == kUnbounded ? "≥ " + num(p.min) : num(p.min) + " … " + num(p.max);
      s << "|" << (first ? " `" + f.name + "` " : std::string(" ")) << "| `" << p.key << "` | "
        << (p.unit.empty() ? "–" : p.unit) << " | " << num(p.default_value) << " | " << range << " | " << p.help
        << " |\n";
      first = false;
    }
  }
  return s.str();
}

FilterModel make_filter_model(std::string_view name, const ParamMap& params, double nominal_dt_s) {
  FilterModel m;
  m.nominal_dt_s = std::isfinite(nominal_dt_s) && nominal_dt_s > 0.0 ? nominal_dt_s : 0.001;
  for (std::size_t i = 1; i <= FilterTypes::kCount && !m.valid(); ++i) {
    with_filter(i, [&](auto f) {
      using F = typename decltype(f)::type;
      if (F::kName != name) return;
      const typename F::Params p = make_params(F::kName, F::kParams, params);
      m.coeffs = F::setup(p, m.nominal_dt_s);
    });
  }
  if (!m.valid()) throw InputError(unknown_filter_message(name));
  return m;
}

FilterData make_filter_data(const FilterModel& model) noexcept {
  FilterData d;
  with_filter(model.coeffs.index(), [&](auto f) { d.state = typename decltype(f)::type::State{}; });
  return d;
}

void update_filter(const FilterModel& model, FilterData& data, const Vec3& gyr_rad_s, const Vec3& acc_m_s2,
                   const Vec3* mag_uT, double dt_s) noexcept {
  with_filter(model.coeffs.index(), [&](auto f) {
    using F = typename decltype(f)::type;
    const auto* c = std::get_if<typename F::Coeffs>(&model.coeffs);
    auto* s = std::get_if<typename F::State>(&data.state);
    if (c != nullptr && s != nullptr)
      guarded_update<F>(*c, model.nominal_dt_s, data.guard, *s, gyr_rad_s, acc_m_s2, mag_uT, dt_s);
  });
}

void rotate_filter_heading(FilterData& data, double dpsi_rad) noexcept {
  with_filter(data.state.index(), [&](auto f) {
    using F = typename decltype(f)::type;
    if (auto* s = std::get_if<typename F::State>(&data.state)) guarded_rotate_heading<F>(data.guard, *s, dpsi_rad);
  });
}

FilterStatus filter_status(const FilterModel& model, const FilterData& data) noexcept {
  FilterStatus st;
  st.flags = data.guard.flags;
  with_filter(model.coeffs.index(), [&](auto f) {
    using F = typename decltype(f)::type;
    if (const auto* s = std::get_if<typename F::State>(&data.state)) st.gyr_bias_rad_s = F::gyr_bias(*s);
  });
  return st;
}

Filter make_filter(std::string_view name, const ParamMap& params, double nominal_dt_s) {
  Filter f;
  f.model = make_filter_model(name, params, nominal_dt_s);
  f.data = make_filter_data(f.model);
  return f;
}

}  // namespace hapticd::fusion
