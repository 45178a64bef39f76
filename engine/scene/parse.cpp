// Scene file parser: YAML → SceneSpec. Reads every section through MapReader (yaml_reader.h), which
// reports unknown keys; collects all errors of a file and throws them together as one SceneError.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "engine/core/input_file.h"
#include "engine/core/serial_spec.h"
#include "engine/fusion/registry.h"
#include "engine/scene/limits.h"
#include "engine/scene/mesh.h"
#include "engine/scene/scene.h"
#include "engine/scene/yaml_reader.h"

namespace hapticd::scene {

using detail::Context;
using detail::MapReader;
using detail::Num;
using detail::show;

// Geometric bounds (README "Entities"): positions within ±1e3 m, sizes and radii in (0, 1e3] m, so that
// nothing derived from them (proxy steps, contact distances, dynamics) overflows at run time.
static const Num kCoordinate_m = Num::range(-1e3, 1e3, "m");
static const Num kSize_m{"m", 0.0, 1e3, true};

std::string Diagnostic::str() const {
  std::string s = where.str() + ": error: ";
  if (!key.empty()) s += "key '" + key + "': ";
  return s + message;
}

static std::string join_diagnostics(const std::vector<Diagnostic>& ds) {
  std::string s;
  for (size_t i = 0; i < ds.size(); ++i) {
    if (i) s += '\n';
    s += ds[i].str();
  }
  return s;
}

SceneError::SceneError(std::vector<Diagnostic> diagnostics)
    : InputError(join_diagnostics(diagnostics)), diagnostics_(std::move(diagnostics)) {}

static size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string did_you_mean(const std::string& key, const std::vector<std::string>& candidates) {
  if (key.size() > 200) return "";
  const std::string* best = nullptr;
  size_t best_d = 0;
  for (const auto& c : candidates) {
    const size_t d = edit_distance(key, c);
    if (!best || d < best_d) {
      best = &c;
      best_d = d;
    }
  }
  // Close enough to be a typo: at most a third of the word, and at least one edit allowed.
  if (!best || best_d == 0 || best_d > std::max<size_t>(1, std::max(key.size(), best->size()) / 3)) return "";
  return " (did you mean '" + *best + "'?)";
}

namespace {

constexpr std::array<const char*, 2> kSideNames = {"left", "right"};
constexpr std::array<const char*, kNumFingers> kFingers = {"thumb", "index", "middle", "ring", "little"};

std::vector<std::string> names_of(const std::vector<DriverDecl>& ds) {
  std::vector<std::string> v;
  for (const auto& d : ds) v.push_back(d.kind);
  return v;
}

std::string quoted_list(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size(); ++i) s += (i ? ", '" : "'") + names[i] + "'";
  return s;
}

const std::vector<DriverDecl>& glove_drivers(const Context& ctx) {
  static const std::vector<DriverDecl> none;
  return ctx.options.drivers ? ctx.options.drivers->gloves : none;
}
const std::vector<DriverDecl>& device_drivers(const Context& ctx) {
  static const std::vector<DriverDecl> none;
  return ctx.options.drivers ? ctx.options.drivers->devices : none;
}

bool file_exists(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

// ---- transforms ---------------------------------------------------------------------------------

Transform read_transform(Context& ctx, const YAML::Node& node, const std::string& context) {
  Transform X;
  MapReader r(ctx, node, context, "transform");
  X.p_m = r.vec3("position", Vec3::Zero(), kCoordinate_m);
  const bool has_q = r.has("orientation"), has_rpy = r.has("rpy_deg");
  if (has_q && has_rpy) {
    ctx.error(*r.get("rpy_deg"), "rpy_deg",
              "give either 'orientation' (quaternion) or 'rpy_deg', not both (in " + context + ")");
    r.get("orientation");
    return X;
  }
  if (has_q) {
    const YAML::Node v = *r.get("orientation");
    auto xs =
        v.IsSequence() && v.size() == 4 ? detail::read_numbers(ctx, v, "orientation", Num::any("")) : std::nullopt;
    if (!v.IsSequence() || v.size() != 4) {
      ctx.error(v, "orientation", "expected a unit quaternion [w, x, y, z], got " + show(v) + " (in " + context + ")");
    } else if (xs) {
      const Quat q((*xs)[0], (*xs)[1], (*xs)[2], (*xs)[3]);
      if (std::abs(q.norm() - 1.0) > 1e-3) {
        ctx.error(v, "orientation",
                  "expected a unit quaternion [w, x, y, z], got one of norm " + detail::fmt(q.norm()) + " (in " +
                      context + ")");
      } else {
        X.q = q.normalized();
      }
    }
  }
  if (has_rpy) {
    if (auto rpy = r.opt_vec3("rpy_deg", Num::any("deg"))) {
      // Extrinsic roll (x), pitch (y), yaw (z): R = Rz(yaw)·Ry(pitch)·Rx(roll).
      const Vec3 a = *rpy * kRadPerDeg;
      X.q = Quat(Eigen::AngleAxisd(a.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(a.y(), Vec3::UnitY()) *
                 Eigen::AngleAxisd(a.x(), Vec3::UnitX()));
    }
  }
  return X;
}

// ---- materials ----------------------------------------------------------------------------------

Material read_material(Context& ctx, const YAML::Node& node, const std::string& context, Material m) {
  MapReader r(ctx, node, context, "material");
  m.where = r.location();
  m.stiffness_N_m = r.number("stiffness", m.stiffness_N_m, Num::positive("N/m"));
  m.damping_Ns_m = r.number("damping", m.damping_Ns_m, Num::nonnegative("N·s/m"));
  m.static_friction = r.number("static_friction", m.static_friction, Num::nonnegative(""));
  const bool has_dyn = r.has("dynamic_friction");
  m.dynamic_friction =
      r.number("dynamic_friction", has_dyn ? m.dynamic_friction : m.static_friction, Num::nonnegative(""));
  if (m.dynamic_friction > m.static_friction) {
    const auto at = has_dyn ? ctx.at(*r.get("dynamic_friction")) : r.location();
    ctx.error(at, "dynamic_friction",
              "expected dynamic_friction <= static_friction (" + detail::fmt(m.static_friction) + "), got " +
                  detail::fmt(m.dynamic_friction) + " (in " + context + ")");
  }
  return m;
}

// ---- entities -----------------------------------------------------------------------------------

// The keys of each shape are engine/contact's (shape.h): a key of another shape is "not allowed here".
Collider read_collider(Context& ctx, const YAML::Node& node, const std::string& context) {
  using contact::ShapeParam;
  Collider c;
  MapReader r(ctx, node, context, "collider");
  c.where = r.location();
  if (!r.valid()) return c;
  std::vector<std::string> names(contact::kShapeNames.begin(), contact::kShapeNames.end());
  if (!r.has("type")) {
    r.missing("type", "one of " + quoted_list(names));
    std::vector<std::string> keys;
    for (const auto& p : contact::kShapeParams) keys.push_back(p.key);
    r.also_known(keys);
    // Don't report the other keys as unknown when the type is what's missing.
    r.entries();
    return c;
  }
  const auto type = r.opt_choice<ColliderType>("type", contact::kShapeNames);
  if (!type) {
    r.entries();  // a wrong type makes every other key's check meaningless
    return c;
  }
  c.type = *type;
  const std::string why = std::string("not used by a ") + contact::shape_decl(c.type).name + " collider";
  std::vector<std::string> other_keys;
  for (const contact::ShapeParamDecl& p : contact::kShapeParams) {
    if (!contact::uses(c.type, p.param)) {
      other_keys.push_back(p.key);
      continue;
    }
    const std::string key = p.key;
    switch (p.param) {
      case ShapeParam::kHalfExtents:
        if (auto h = r.opt_vec3(key, kSize_m)) {
          c.half_extents_m = *h;
        } else if (!r.has(key)) {
          r.missing(key, "[x, y, z] half sizes (m), each > 0");
        }
        break;
      case ShapeParam::kRadius:
        c.radius_m = r.required_number(key, kSize_m);
        break;
      case ShapeParam::kHeight:
        c.height_m = r.required_number(key, kSize_m);
        break;
      case ShapeParam::kNormal: {
        const auto n = r.opt_vec3(key, Num::any(""));
        if (n && n->norm() < 1e-9) {
          ctx.error(*r.get(key), key, "expected a non-zero normal vector [x, y, z] (in " + context + ")");
        } else if (n) {
          c.normal = n->normalized();
        }
        break;
      }
      case ShapeParam::kOffset:
        c.offset_m = r.number(key, 0.0, kCoordinate_m);
        break;
      case ShapeParam::kFile:
        if (const auto file = r.opt_string(key)) {
          c.mesh_file = ctx.resolve(*file);
        } else if (!r.has(key)) {
          r.missing(key, "the path of an .obj or .stl file, relative to the scene file");
        }
        break;
      case ShapeParam::kScale:
        c.mesh_scale = r.number(key, 1.0, Num::positive(""));
        break;
    }
  }
  r.not_applicable(other_keys, why);
  if (!c.mesh_file.empty() && ctx.options.load_files) {
    try {
      c.mesh = load_mesh(c.mesh_file, c.mesh_scale);  // checked after scaling
    } catch (const InputError& e) {
      ctx.error(*r.get("file"), "file", std::string("cannot load mesh: ") + e.what());
    }
  }
  return c;
}

RigidBody read_body(Context& ctx, const YAML::Node& node, const std::string& context) {
  RigidBody b;
  MapReader r(ctx, node, context, "rigid_body");
  b.where = r.location();
  b.type = r.choice("type", contact::kMotionNames, BodyType::kStatic);
  if (b.type == BodyType::kDynamic) {
    b.mass_kg = r.required_number("mass", Num::positive("kg"));
  } else {
    r.not_applicable({"mass"}, "only dynamic bodies have a mass");
  }
  return b;
}

Entity read_entity(Context& ctx, const YAML::Node& node, size_t index, const std::map<std::string, Material>& materials,
                   const Material& default_material) {
  Entity e;
  std::string context = "entities[" + std::to_string(index) + "]";
  MapReader r(ctx, node, context);
  e.where = r.location();
  if (!r.valid()) return e;
  if (auto n = r.opt_string("name")) {
    e.name = *n;
    context = "entities[" + e.name + "]";
    if (e.name.empty()) ctx.error(*r.get("name"), "name", "expected a non-empty entity name");
  } else if (!r.has("name")) {
    r.missing("name", "a unique entity name");
  }
  if (auto t = r.get("transform")) e.X_WE = read_transform(ctx, *t, context + ".transform");
  if (auto c = r.get("collider")) e.collider = read_collider(ctx, *c, context + ".collider");
  if (auto b = r.get("rigid_body")) e.body = read_body(ctx, *b, context + ".rigid_body");
  e.material = default_material;
  if (auto m = r.get("material")) {
    if (m->IsScalar()) {
      const auto it = materials.find(m->Scalar());
      if (it == materials.end()) {
        std::vector<std::string> names;
        for (const auto& [k, v] : materials) names.push_back(k);
        ctx.error(
            *m, "material",
            "no material named '" + m->Scalar() + "' in 'materials:'" +
                (names.empty() ? std::string(" (the scene defines none)") : " (defined: " + quoted_list(names) + ")") +
                did_you_mean(m->Scalar(), names));
      } else {
        e.material = it->second;
      }
    } else {
      Material base;
      base.name.clear();
      e.material = read_material(ctx, *m, context + ".material", base);
    }
  }
  if (e.body.type == BodyType::kDynamic) {
    if (!e.collider) {
      ctx.error(e.body.where, "rigid_body", "a dynamic body needs a collider (in " + context + ")");
    } else if (!contact::shape_decl(e.collider->type).dynamic_ok) {
      ctx.error(e.body.where, "rigid_body",
                std::string("a dynamic body cannot have a ") + contact::shape_decl(e.collider->type).name +
                    " collider (only static or kinematic) (in " + context + ")");
    }
  }
  return e;
}

// ---- late-validated maps --------------------------------------------------------------------------

ParamMap read_params(Context& ctx, const YAML::Node& node, const std::string& key, const std::string& context, Num n) {
  ParamMap p;
  MapReader r(ctx, node, context, key);
  p.where = r.location();
  for (const auto& [k, v] : r.entries()) {
    double x = 0.0;
    if (!detail::decode_number(v, x) || !n.ok(x)) {
      ctx.error(v, k.Scalar(), "expected " + n.describe() + ", got " + show(v) + " (in " + context + ")");
      continue;
    }
    p.entries[k.Scalar()] = Param{x, ctx.at(v)};
  }
  return p;
}

// Without a driver catalogue (ParseOptions::drivers): the value typed by its look.
void read_untyped_option(Context& ctx, const YAML::Node& k, const YAML::Node& v, OptionMap& out) {
  const SourceLocation at = ctx.at(v);
  bool b = false;
  int64_t i = 0;
  double x = 0.0;
  if (v.IsSequence()) {
    if (auto xs = detail::read_numbers(ctx, v, k.Scalar(), Num::any(""))) out.entries[k.Scalar()] = {*xs, at};
  } else if (!v.IsScalar()) {
    ctx.error(v, k.Scalar(), "expected a value or a list of numbers, got " + show(v));
  } else if (detail::decode_integer(v, i)) {
    out.entries[k.Scalar()] = {i, at};
  } else if (detail::decode_number(v, x)) {
    out.entries[k.Scalar()] = {x, at};
  } else if (detail::decode_bool(v, b)) {
    out.entries[k.Scalar()] = {b, at};
  } else {
    out.entries[k.Scalar()] = {v.Scalar(), at};
  }
}

OptionMap read_options(Context& ctx, const YAML::Node& node, const DriverDecl* decl, const std::string& context) {
  OptionMap out;
  MapReader r(ctx, node, context, "options");
  out.where = r.location();
  std::vector<std::string> keys;
  if (decl)
    for (const auto& o : decl->options) keys.push_back(o.key);
  for (const auto& entry : r.entries()) {
    const YAML::Node& k = entry.first;  // named, not a structured binding: lambdas below capture them
    const YAML::Node& v = entry.second;
    const std::string key = k.Scalar();
    if (!decl) {
      if (!ctx.options.drivers) read_untyped_option(ctx, k, v, out);
      continue;  // else the driver itself is already reported
    }
    const auto it =
        std::find_if(decl->options.begin(), decl->options.end(), [&](const OptionDecl& o) { return o.key == key; });
    if (it == decl->options.end()) {
      ctx.error(k, key,
                "unknown option for driver '" + decl->kind + "' (in " + context + ")" +
                    (keys.empty() ? std::string(": it takes no options")
                                  : did_you_mean(key, keys) + (keys.size() <= 10 ? "; known: " + quoted_list(keys)
                                                                                 : "; see engine/scene/README.md")));
      continue;
    }
    const Num n{"", it->lo, it->hi, false};
    const SourceLocation at = ctx.at(v);
    auto bad = [&](const std::string& expected) {
      ctx.error(v, key, "expected " + expected + ", got " + show(v) + " (in " + context + ")");
    };
    switch (it->type) {
      case OptionType::kBool: {
        bool b = false;
        if (detail::decode_bool(v, b))
          out.entries[key] = {b, at};
        else
          bad("true or false");
        break;
      }
      case OptionType::kInteger: {
        int64_t i = 0;
        if (detail::decode_integer(v, i) && n.ok(static_cast<double>(i)))
          out.entries[key] = {i, at};
        else
          bad("an integer" + n.describe().substr(8));
        break;
      }
      case OptionType::kNumber: {
        double x = 0.0;
        if (detail::decode_number(v, x) && n.ok(x))
          out.entries[key] = {x, at};
        else
          bad(n.describe());
        break;
      }
      case OptionType::kString:
        if (!v.IsScalar()) {
          bad("a string");
        } else if (!it->choices.empty() &&
                   std::find(it->choices.begin(), it->choices.end(), v.Scalar()) == it->choices.end()) {
          bad("one of " + quoted_list(it->choices));
        } else {
          out.entries[key] = {v.Scalar(), at};
        }
        break;
      case OptionType::kNumbers: {
        const auto xs = detail::read_numbers(ctx, v, key, n);
        if (xs && it->count != 0 && xs->size() != it->count) {
          bad("a list of " + std::to_string(it->count) + " numbers");
        } else if (xs) {
          out.entries[key] = {*xs, at};
        }
        break;
      }
    }
  }
  return out;
}

// "kind" or "kind:argument", checked against the declared drivers.
DriverSpec read_driver(Context& ctx, MapReader& r, const std::vector<DriverDecl>& drivers,
                       const DriverDecl** decl_out) {
  DriverSpec d;
  d.text = "sim";
  d.kind = "sim";
  d.where = r.location();
  *decl_out = find_driver(drivers, "sim");
  const auto v = r.get("driver");
  if (!v) return d;
  d.where = ctx.at(*v);
  if (!v->IsScalar()) {
    ctx.error(*v, "driver",
              "expected a driver spec such as 'sim' or 'serial:/dev/ttyUSB0@57600', got " + show(*v) + " (in " +
                  r.context() + ")");
    return d;
  }
  d.text = v->Scalar();
  const auto colon = d.text.find(':');
  d.kind = d.text.substr(0, colon);
  d.argument = colon == std::string::npos ? "" : d.text.substr(colon + 1);
  const DriverDecl* decl = find_driver(drivers, d.kind);
  *decl_out = decl;
  if (!decl && ctx.options.drivers) {
    ctx.error(*v, "driver",
              "unknown driver '" + d.kind + "', expected one of " + quoted_list(names_of(drivers)) + " (in " +
                  r.context() + ")" + did_you_mean(d.kind, names_of(drivers)));
    return d;
  }
  // without a catalogue (!decl) any kind passes; serial and replay arguments are still checked
  if (decl && decl->argument.empty() && colon != std::string::npos) {
    ctx.error(*v, "driver", "driver '" + d.kind + "' takes no argument, got '" + d.text + "' (in " + r.context() + ")");
  } else if (decl && decl->argument_required && d.argument.empty()) {
    ctx.error(*v, "driver",
              "expected '" + d.kind + ":" + decl->argument + "', got '" + d.text + "' (in " + r.context() + ")");
  } else if (d.kind == "serial") {
    try {
      (void)parse_serial_target(d.argument, kMinSerialBaud);  // the command line's rule (engine/core/serial_spec.h)
    } catch (const InputError& e) {
      ctx.error(*v, "driver", std::string(e.what()) + " (in " + r.context() + ")");
    }
  } else if (d.kind == "replay") {
    d.argument = ctx.resolve(d.argument);
    if (ctx.options.load_files && !file_exists(d.argument))
      ctx.error(*v, "driver", "cannot open replay file '" + d.argument + "' (in " + r.context() + ")");
  }
  return d;
}

// ---- sections ----------------------------------------------------------------------------------

TrackerSpec read_tracker(Context& ctx, const YAML::Node& node) {
  TrackerSpec t;
  MapReader r(ctx, node, "hand.tracker", "tracker");
  t.enabled = true;
  t.where = r.location();
  if (auto o = r.get("offset")) t.X_TP = read_transform(ctx, *o, "hand.tracker.offset");
  t.latency_s = r.number("latency_s", t.latency_s, Num::range(0.0, 0.2, "s"));
  t.tau_s = r.number("tau_s", t.tau_s, Num::range(0.0, 60.0, "s"));
  t.timeout_s = r.number("timeout_s", t.timeout_s, Num::range(0.01, 10.0, "s"));
  return t;
}

HandSpec read_hand(Context& ctx, const YAML::Node& node) {
  HandSpec h;
  MapReader r(ctx, node, "hand", "hand");
  h.where = r.location();
  h.side = r.choice("side", kSideNames, HandSide::kRight);
  h.hand_length_m = r.number("hand_length_m", h.hand_length_m, Num::range(0.05, 0.4, "m"));
  h.hand_breadth_m = r.number("hand_breadth_m", h.hand_breadth_m, Num::range(0.03, 0.2, "m"));
  if (auto ll = r.get("link_lengths")) {
    MapReader lr(ctx, *ll, "hand.link_lengths", "link_lengths");
    for (size_t f = 0; f < kNumFingers; ++f) {
      const auto v = lr.get(kFingers[f]);
      if (!v) continue;
      const size_t want = f == 0 ? 3 : 4;
      auto xs = detail::read_numbers(ctx, *v, kFingers[f], Num::range(0.001, 0.2, "m"));
      if (xs && xs->size() != want) {
        ctx.error(*v, kFingers[f],
                  "expected " + std::to_string(want) + " lengths (m) " +
                      (f == 0 ? "[metacarpal, proximal, distal]" : "[metacarpal, proximal, middle, distal]") +
                      ", got " + std::to_string(xs->size()) + " (in hand.link_lengths)");
      } else if (xs) {
        h.link_lengths_m[f] = *xs;
      }
    }
  }
  h.sensor_layout = r.choice("sensor_layout", hand::kLayoutNames, hand::LayoutId::kPaper12);
  if (auto w = r.get("wrist")) h.X_WA = read_transform(ctx, *w, "hand.wrist");
  h.joint_heading_tau_s = r.opt_number("joint_heading_tau_s", Num::range(0.0, 60.0, "s"));
  h.device_compensation = r.boolean("device_compensation", false);
  if (auto t = r.get("tracker")) h.tracker = read_tracker(ctx, *t);
  if (auto c = r.opt_string("calibration")) {
    h.calibration_file = ctx.resolve(*c);
    if (ctx.options.load_files && !file_exists(h.calibration_file))
      ctx.error(*r.get("calibration"), "calibration", "cannot open calibration file '" + h.calibration_file + "'");
  }
  return h;
}

GloveSpec read_glove(Context& ctx, const YAML::Node& node) {
  GloveSpec g;
  MapReader r(ctx, node, "glove", "glove");
  g.where = r.location();
  const DriverDecl* decl = nullptr;
  g.driver = read_driver(ctx, r, glove_drivers(ctx), &decl);
  if (auto o = r.get("options")) g.options = read_options(ctx, *o, decl, "glove.options");
  g.imu_delay_s = r.number("imu_delay_s", g.imu_delay_s, Num::range(0.0, 0.05, "s"));
  return g;
}

FilterSpec read_filter(Context& ctx, const YAML::Node& node) {
  FilterSpec f;
  MapReader r(ctx, node, "filter", "filter");
  f.where = r.location();
  // name and parameters as engine/fusion's registry declares them
  const std::vector<std::string> names = fusion::filter_names();
  if (auto v = r.get("name")) {
    if (v->IsScalar() && fusion::find_filter(v->Scalar()) != nullptr) {
      f.name = v->Scalar();
    } else {
      std::string list;
      for (const std::string& n : names) list += (list.empty() ? "'" : ", '") + n + "'";
      ctx.error(*v, "name",
                "expected one of " + list + ", got " + show(*v) + " (in filter)" +
                    (v->IsScalar() ? did_you_mean(v->Scalar(), names) : ""));
      f.name.clear();  // parameters cannot be checked
    }
  }
  f.params.where = r.location();
  if (auto p = r.get("params")) f.params = read_params(ctx, *p, "params", "filter.params", Num::any(""));
  if (const fusion::FilterDecl* decl = fusion::find_filter(f.name)) {
    std::vector<std::string> keys;
    for (const fusion::ParamDecl& d : decl->params) keys.push_back(d.key);
    for (const auto& [key, p] : f.params.entries) {
      const std::string e = fusion::param_error(f.name, decl->params, key, p.value);
      if (!e.empty()) ctx.error(p.where, key, e + (fusion::find_param(*decl, key) ? "" : did_you_mean(key, keys)));
    }
  }
  if (f.name.empty()) f.name = "gn-cf";
  return f;
}

std::vector<DeviceSpec> read_devices(Context& ctx, const YAML::Node& node) {
  std::vector<DeviceSpec> out;
  if (!node.IsSequence()) {
    if (!node.IsNull()) ctx.error(node, "devices", "expected a list of devices, got " + show(node));
    return out;
  }
  std::array<SourceLocation, kNumFingers> seen{};
  size_t i = 0;
  for (const YAML::Node& item : node) {
    if (ctx.full()) break;  // enough said; bounds the work on pathological files
    const std::string context = "devices[" + std::to_string(i++) + "]";
    MapReader r(ctx, item, context);
    if (!r.valid()) continue;
    DeviceSpec d;
    d.where = r.location();
    if (!r.has("finger")) {
      r.missing("finger", "one of 'thumb', 'index', 'middle', 'ring', 'little'");
    } else {
      d.finger = r.choice("finger", kFingers, Finger::kIndex);
      const auto f = static_cast<size_t>(d.finger);
      const auto at = ctx.at(*r.get("finger"));
      if (seen[f].line > 0) {
        ctx.error(at, "finger",
                  std::string("a second device on the ") + kFingers[f] + " finger (the first is at line " +
                      std::to_string(seen[f].line) + ")");
      }
      seen[f] = at;
    }
    const DriverDecl* decl = nullptr;
    d.driver = read_driver(ctx, r, device_drivers(ctx), &decl);
    d.options.where = r.location();
    if (auto o = r.get("options")) d.options = read_options(ctx, *o, decl, context + ".options");
    d.geometry.where = r.location();
    if (auto g = r.get("geometry")) d.geometry = read_params(ctx, *g, "geometry", context + ".geometry", Num::any(""));
    d.max_force_N = r.number("max_force_n", 1.5, Num::positive("N"));
    if (auto c = r.opt_string("calibration")) {
      d.calibration_file = ctx.resolve(*c);
      d.calibration_where = ctx.at(*r.get("calibration"));
      if (ctx.options.load_files && !file_exists(d.calibration_file))
        ctx.error(*r.get("calibration"), "calibration",
                  "cannot open device calibration file '" + d.calibration_file + "'");
    }
    out.push_back(std::move(d));
  }
  return out;
}

LoopSpec read_loop(Context& ctx, const YAML::Node& node) {
  LoopSpec l;
  MapReader r(ctx, node, "loop", "loop");
  l.where = r.location();
  l.rate_hz = r.number("rate_hz", l.rate_hz, Num{"Hz", 0.0, 100000.0, true});
  l.clock = r.choice("clock", kClockNames, ClockKind::kRealtime);
  l.duration_s = r.number("duration_s", l.duration_s, Num::nonnegative("s"));
  l.seed = static_cast<uint64_t>(r.integer("seed", 1, 0, std::numeric_limits<int64_t>::max()));
  l.spawn_slots = static_cast<int>(r.integer("spawn_slots", l.spawn_slots, 0, kMaxSpawnSlots));
  if (auto w = r.get("watchdog")) {
    MapReader wr(ctx, *w, "loop.watchdog", "watchdog");
    WatchdogSpec& s = l.watchdog;
    s.misses = static_cast<int>(wr.integer("misses", s.misses, 1, 1000000));
    s.policy = wr.choice("policy", kWatchdogPolicyNames, s.policy);
    s.stable_s = wr.number("stable_s", s.stable_s, Num::range(0.0, 3600.0, "s"));
    s.ramp_s = wr.number("ramp_s", s.ramp_s, Num::range(0.0, 60.0, "s"));
    s.max_trips = static_cast<int>(wr.integer("max_trips", s.max_trips, 1, 1000000));
  }
  if (auto rt = r.get("realtime")) {
    MapReader rr(ctx, *rt, "loop.realtime", "realtime");
    RealtimeSpec& s = l.realtime;
    s.priority = static_cast<int>(rr.integer("priority", s.priority, 0, 99));
    s.lock_memory = rr.boolean("lock_memory", s.lock_memory);
    s.cpu = static_cast<int>(rr.integer("cpu", s.cpu, -1, 1023));
    s.stack_kib = static_cast<int>(rr.integer("stack_kib", s.stack_kib, 0, 8192));
  }
  return l;
}

OutputsSpec read_outputs(Context& ctx, const YAML::Node& node) {
  OutputsSpec o;
  MapReader r(ctx, node, "outputs", "outputs");
  o.where = r.location();
  o.record_dir = r.string("record", "");
  o.plots = r.boolean("plots", false);
  o.dds.where = r.location();
  o.dds.topic_rates_hz.where = r.location();
  if (auto d = r.get("dds")) {
    MapReader dr(ctx, *d, "outputs.dds", "dds");
    o.dds.where = dr.location();
    o.dds.enabled = dr.boolean("enabled", false);
    o.dds.domain_id = static_cast<int>(dr.integer("domain_id", 0, 0, 232));
    o.dds.topic_rates_hz.where = dr.location();
    if (auto rates = dr.get("rates"))
      o.dds.topic_rates_hz = read_params(ctx, *rates, "rates", "outputs.dds.rates", Num::positive("Hz"));
    o.dds.publish.where = dr.location();
    if (auto publish = dr.get("publish"))
      o.dds.publish = read_params(ctx, *publish, "publish", "outputs.dds.publish", Num::positive(""));
  }
  return o;
}

FingerScript read_finger_script(Context& ctx, const YAML::Node& node, const std::string& context) {
  FingerScript s;
  MapReader r(ctx, node, context);
  s.where = r.location();
  if (!r.valid()) return s;
  const bool has_waypoints = r.has("waypoints");
  s.motion = r.choice("motion", kScriptMotionNames, ScriptMotion::kWaypoints);
  if (s.motion == ScriptMotion::kWaypoints) {
    r.not_applicable({"start", "depth_m", "period_s"}, "only for motion 'press' or 'slide'");
    if (!has_waypoints) {
      r.missing("waypoints", "a list of {t_s, position} (or a 'motion:' name)");
      return s;
    }
    const YAML::Node list = *r.get("waypoints");
    if (!list.IsSequence() || list.size() == 0) {
      ctx.error(
          list, "waypoints",
          "expected a non-empty list of {t_s: s, position: [x, y, z] m}, got " + show(list) + " (in " + context + ")");
      return s;
    }
    size_t i = 0;
    for (const YAML::Node& item : list) {
      if (ctx.full()) break;
      const std::string wc = context + ".waypoints[" + std::to_string(i++) + "]";
      MapReader wr(ctx, item, wc);
      if (!wr.valid()) continue;
      Waypoint w;
      w.t_s = wr.required_number("t_s", Num::nonnegative("s"));
      if (auto p = wr.opt_vec3("position", kCoordinate_m)) {
        w.p_W_m = *p;
      } else if (!wr.has("position")) {
        wr.missing("position", "[x, y, z] in the world frame (m)");
      }
      if (!s.waypoints.empty() && w.t_s <= s.waypoints.back().t_s && wr.has("t_s"))
        ctx.error(*wr.get("t_s"), "t_s",
                  "expected times strictly increasing, got " + detail::fmt(w.t_s) + " after " +
                      detail::fmt(s.waypoints.back().t_s) + " (in " + wc + ")");
      else
        s.waypoints.push_back(w);
    }
  } else {
    r.not_applicable({"waypoints"}, "only without 'motion' (or with motion 'waypoints')");
    if (auto p = r.opt_vec3("start", kCoordinate_m)) {
      s.start_W_m = *p;
    } else if (!r.has("start")) {
      r.missing("start", "[x, y, z] starting fingertip position in the world frame (m)");
    }
    s.depth_m = r.number("depth_m", s.depth_m, kSize_m);
    s.period_s = r.number("period_s", s.period_s, Num::positive("s"));
  }
  return s;
}

ScriptSpec read_script(Context& ctx, const YAML::Node& node) {
  ScriptSpec sc;
  MapReader r(ctx, node, "script", "script");
  sc.where = r.location();
  for (size_t f = 0; f < kNumFingers; ++f)
    if (auto v = r.get(kFingers[f])) sc.fingers[f] = read_finger_script(ctx, *v, std::string("script.") + kFingers[f]);
  return sc;
}

// A hand's sections (hand, glove, filter, devices) from `r`: the scene's top level, or an entry of hands:.
HandEntrySpec read_hand_entry(Context& ctx, MapReader& r) {
  HandEntrySpec e;
  e.where = r.location();
  e.hand.where = r.location();
  if (auto h = r.get("hand")) e.hand = read_hand(ctx, *h);
  e.glove.where = e.glove.driver.where = e.glove.options.where = r.location();
  e.glove.driver.text = e.glove.driver.kind = "sim";
  if (auto g = r.get("glove")) e.glove = read_glove(ctx, *g);
  e.filter.where = e.filter.params.where = r.location();
  if (auto f = r.get("filter")) e.filter = read_filter(ctx, *f);
  if (auto d = r.get("devices")) e.devices = read_devices(ctx, *d);
  return e;
}

// hands: a list of one or two entries, each {hand, glove, filter, devices}, on different sides.
std::vector<HandEntrySpec> read_hands(Context& ctx, const YAML::Node& node, const SourceLocation& parent) {
  std::vector<HandEntrySpec> out;
  if (!node.IsSequence() || node.size() == 0 || node.size() > static_cast<size_t>(kMaxSceneHands)) {
    ctx.error(node.IsNull() ? parent : ctx.at(node), "hands",
              "expected a list of one or two hands (each {hand, glove, filter, devices}), got " + show(node));
    return out;
  }
  size_t i = 0;
  for (const YAML::Node& item : node) {
    MapReader r(ctx, item, "hands[" + std::to_string(i++) + "]");
    if (!r.valid()) continue;
    if (!r.has("hand"))
      r.missing("hand", "the hand's section ({side: right|left, ...}): the hands are told apart by side");
    out.push_back(read_hand_entry(ctx, r));
    if (out.size() == 2 && out[0].hand.side == out[1].hand.side)
      ctx.error(out[1].hand.where, "side",
                std::string("both hands are '") + kSideNames[static_cast<size_t>(out[1].hand.side)] +
                    "': the two hands of a scene need different sides (their state and frames are keyed by it)");
  }
  return out;
}

SceneSpec read_root(Context& ctx, const YAML::Node& root) {
  SceneSpec s;
  s.file = ctx.file;
  s.name = std::filesystem::path(ctx.file).stem().string();
  if (!root.IsMap()) {
    ctx.error(root, "", std::string("expected a map starting with 'format: ") + kSceneFormat + "', got " + show(root));
    return s;
  }
  MapReader r(ctx, root, "the scene");
  const auto format = r.get("format");
  if (!format) {
    r.missing("format", std::string("'") + kSceneFormat + "' (the first line of every scene file)");
    r.entries();  // the rest would only add noise
    return s;
  }
  if (!format->IsScalar() || format->Scalar() != kSceneFormat) {
    ctx.error(*format, "format",
              "unsupported scene format " + show(*format) + ": this hapticd reads '" + kSceneFormat + "'");
    r.entries();
    return s;
  }
  s.name = r.string("name", s.name);
  s.description = r.string("description", "");

  // materials first: entities refer to them by name, wherever they are in the file.
  Material default_material;
  default_material.name = "default";
  if (auto m = r.get("materials")) {
    MapReader mr(ctx, *m, "materials", "materials");
    for (const auto& [k, v] : mr.entries()) {
      Material base;
      base.name = k.Scalar();
      s.materials[base.name] = read_material(ctx, v, "materials." + base.name, base);
    }
  }
  if (const auto it = s.materials.find("default"); it != s.materials.end()) default_material = it->second;

  if (auto e = r.get("entities")) {
    if (!e->IsSequence()) {
      if (!e->IsNull()) ctx.error(*e, "entities", "expected a list of entities, got " + show(*e));
    } else {
      std::map<std::string, int> first_line;
      size_t i = 0;
      for (const YAML::Node& item : *e) {
        if (ctx.full()) break;
        Entity ent = read_entity(ctx, item, i++, s.materials, default_material);
        if (!ent.name.empty()) {
          const auto [it, fresh] = first_line.emplace(ent.name, ent.where.line);
          if (!fresh) {
            ctx.error(
                ent.where, "name",
                "duplicate entity name '" + ent.name + "' (first defined at line " + std::to_string(it->second) + ")");
            continue;
          }
        }
        s.entities.push_back(std::move(ent));
      }
    }
  }
  if (auto hs = r.get("hands")) {
    for (const char* key : {"hand", "glove", "filter", "devices"}) {
      if (auto v = r.get(key))
        ctx.error(*v, key,
                  std::string("a scene with 'hands:' gives each hand its own '") + key +
                      "' inside its entry of hands: (engine/scene/README.md \"Two hands\")");
    }
    std::vector<HandEntrySpec> hands = read_hands(ctx, *hs, r.location());
    if (!hands.empty()) {
      s.hand = std::move(hands[0].hand);
      s.glove = std::move(hands[0].glove);
      s.filter = std::move(hands[0].filter);
      s.devices = std::move(hands[0].devices);
      s.more_hands.assign(std::make_move_iterator(hands.begin() + 1), std::make_move_iterator(hands.end()));
    }
  } else {
    HandEntrySpec one = read_hand_entry(ctx, r);
    s.hand = std::move(one.hand);
    s.glove = std::move(one.glove);
    s.filter = std::move(one.filter);
    s.devices = std::move(one.devices);
  }
  s.loop.where = r.location();
  if (auto l = r.get("loop")) s.loop = read_loop(ctx, *l);
  s.outputs.where = s.outputs.dds.where = s.outputs.dds.topic_rates_hz.where = r.location();
  if (auto o = r.get("outputs")) s.outputs = read_outputs(ctx, *o);
  if (auto sc = r.get("script")) s.script = read_script(ctx, *sc);

  if (s.glove.driver.kind == "none" && (!s.script || s.script->empty()))
    ctx.error(s.glove.driver.where, "driver", "glove driver 'none' needs a 'script:' section to move the fingertips");
  for (const HandEntrySpec& h : s.more_hands) {
    if (h.glove.driver.kind == "none")
      ctx.error(h.glove.driver.where, "driver",
                "the second hand needs a glove: a script moves the first hand's fingertips only");
  }
  return s;
}

}  // namespace

SceneSpec parse_scene(const std::string& yaml_text, const std::string& file_name, const std::string& base_dir,
                      const ParseOptions& options) {
  Context ctx{file_name, base_dir, options, {}};
  SceneSpec spec;
  try {
    // the limits first, from the event stream: the node tree of a hostile file would cost ~80x its size
    if (detail::check_limits(ctx, yaml_text)) {
      detail::TextStreamBuf buf(yaml_text);
      std::istream in(&buf);
      const YAML::Node root = YAML::Load(in);
      spec = read_root(ctx, root);
      spec.text = yaml_text;
    }
  } catch (const YAML::ParserException& e) {
    ctx.error(ctx.at(e.mark), "", "YAML syntax: " + e.msg);
  } catch (const YAML::Exception& e) {
    ctx.error(ctx.at(e.mark), "", "YAML: " + e.msg);
  }
  if (!ctx.diagnostics.empty()) {
    std::stable_sort(ctx.diagnostics.begin(), ctx.diagnostics.end(), [](const Diagnostic& a, const Diagnostic& b) {
      return std::tie(a.where.line, a.where.column) < std::tie(b.where.line, b.where.column);
    });
    if (ctx.suppressed > 0)
      ctx.diagnostics.push_back({SourceLocation{file_name, 0, 0}, "",
                                 "... and " + std::to_string(ctx.suppressed) + " more errors (not shown)"});
    throw SceneError(std::move(ctx.diagnostics));
  }
  return spec;
}

SceneSpec load_scene(const std::string& path, const ParseOptions& options) {
  std::string text;
  try {
    text = read_input_file(path, "scene file", kMaxSceneFileBytes);  // regular file, at most 64 MiB
  } catch (const InputError& e) {
    std::string why = e.what();  // "path: reason": the diagnostic prints the path itself
    if (const std::string prefix = e.where().str() + ": "; why.rfind(prefix, 0) == 0) why.erase(0, prefix.size());
    throw SceneError({Diagnostic{e.where(), "", why}});
  }
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return parse_scene(text, path, dir, options);
}

}  // namespace hapticd::scene
