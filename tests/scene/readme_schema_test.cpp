// engine/scene/README.md against the declarations, so the format reference cannot drift: the tables'
// key names (against every key the parser asks for), the collider shapes and their keys
// (engine/contact/shape.h), the enums' names (shapes, motions, sensor layouts), the defaults of the
// sections (against a parsed minimal scene) and the driver options' types and defaults (the drivers'
// declarations, drivers::catalog()).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "tests/scene/test_util.h"

namespace hapticd::scene {
namespace {

using Row = std::vector<std::string>;

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(' ');
  const auto e = s.find_last_not_of(' ');
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

// Cells of a markdown table row, split at '|' not escaped as '\|' (the escape is kept as '|').
Row cells(const std::string& line) {
  Row out;
  std::string cur;
  for (size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
      cur += '|';
      ++i;
    } else if (line[i] == '|') {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur += line[i];
    }
  }
  return out;
}

struct Readme {
  // heading ("## Hand", "### Colliders") → the body rows of every table under it, until the next heading
  std::map<std::string, std::vector<Row>> tables;

  explicit Readme(const std::string& path) {
    std::ifstream in(path);
    EXPECT_TRUE(in) << path;
    std::string line, heading;
    bool header_seen = false;
    while (std::getline(in, line)) {
      if (line.rfind("#", 0) == 0) {
        heading = line;
        header_seen = false;
      } else if (line.rfind("|", 0) == 0) {
        if (line.rfind("| ---", 0) == 0) continue;
        if (!header_seen) {
          header_seen = true;  // the table's header row
          continue;
        }
        tables[heading].push_back(cells(line));
      } else {
        header_seen = false;
      }
    }
  }
  const std::vector<Row>& at(const std::string& heading) const {
    static const std::vector<Row> none;
    const auto it = tables.find(heading);
    EXPECT_TRUE(it != tables.end()) << "no table under '" << heading << "' in engine/scene/README.md";
    return it == tables.end() ? none : it->second;
  }
};

const Readme& readme() {
  static const Readme r(std::string(std::getenv("HAPTICD_SOURCE_DIR") ? std::getenv("HAPTICD_SOURCE_DIR") : ".") +
                        "/engine/scene/README.md");
  return r;
}

// `a` → a; "`a` | `b`" → {a, b}
std::string unquote(const std::string& s) {
  return s.size() >= 2 && s.front() == '`' && s.back() == '`' ? s.substr(1, s.size() - 2) : s;
}
std::vector<std::string> alternatives(const std::string& cell) {
  std::vector<std::string> out;
  std::stringstream ss(cell);
  std::string item;
  while (std::getline(ss, item, '|')) out.push_back(unquote(trim(item)));
  return out;
}
template <size_t N>
std::vector<std::string> names(const std::array<const char*, N>& a) {
  return std::vector<std::string>(a.begin(), a.end());
}

// The first column's keys of a section's table(s), in README order.
std::vector<std::string> readme_keys(const std::string& heading) {
  std::vector<std::string> keys;
  for (const Row& r : readme().at(heading)) keys.push_back(unquote(r.at(0)));
  return keys;
}
const Row* readme_row(const std::string& heading, const std::string& key) {
  for (const Row& r : readme().at(heading))
    if (unquote(r.at(0)) == key) return &r;
  ADD_FAILURE() << "no row '" << key << "' under '" << heading << "'";
  return nullptr;
}

// A scene with every section and every kind of entry, so the parser asks for every key it knows.
constexpr const char* kFullScene = R"(format: hapticd-scene/1
name: full
description: every section
materials:
  rubber: {stiffness: 800}
entities:
  - name: ball
    transform: {position: [0, 0, 1]}
    collider: {type: sphere, radius: 0.04}
    rigid_body: {type: dynamic, mass: 0.2}
    material: rubber
hand:
  link_lengths: {index: [0.07, 0.04, 0.025, 0.02]}
  wrist: {position: [0, 0, 0.8]}
  tracker: {latency_s: 0.02}
glove: {driver: sim, options: {seed: 2}}
filter: {name: gn-cf}
devices:
  - {finger: index, driver: sim}
loop: {rate_hz: 1000, watchdog: {misses: 10}, realtime: {priority: 0}}
outputs: {dds: {enabled: false}}
script:
  index:
    waypoints:
      - {t_s: 0, position: [0, 0, 0.9]}
  thumb: {motion: press, start: [0, 0, 0.9]}
)";

// section (as the parser names it, indices and names dropped: "entities.transform") → keys asked for
std::map<std::string, std::set<std::string>> keys_the_parser_reads() {
  std::vector<std::pair<std::string, std::string>> read;
  ParseOptions o = test::with_drivers();
  o.keys_read = &read;
  test::parse(kFullScene, o);
  std::map<std::string, std::set<std::string>> out;
  for (const auto& [section, key] : read) {
    std::string s;
    int depth = 0;
    for (char ch : section) {
      if (ch == '[')
        ++depth;
      else if (ch == ']')
        --depth;
      else if (depth == 0)
        s += ch;
    }
    if (s.rfind("materials.", 0) == 0) s = "materials.*";
    if (s.rfind("script.", 0) == 0 && s.find('.', 7) == std::string::npos) s = "script.*";
    out[s].insert(key);
  }
  return out;
}

// The parser's keys of `section`, with the keys of the sub-maps listed in `nested` as "key.sub".
std::set<std::string> flattened(const std::map<std::string, std::set<std::string>>& read, const std::string& section,
                                const std::vector<std::string>& nested) {
  std::set<std::string> out;
  for (const std::string& k : read.at(section)) {
    if (std::find(nested.begin(), nested.end(), k) == nested.end()) {
      out.insert(k);
      continue;
    }
    for (const std::string& sub : read.at(section + "." + k)) out.insert(k + "." + sub);
  }
  return out;
}

std::set<std::string> as_set(const std::vector<std::string>& v) { return std::set<std::string>(v.begin(), v.end()); }

TEST(ReadmeSchema, SectionKeysAreTheKeysTheParserReads) {
  const auto read = keys_the_parser_reads();
  EXPECT_EQ(as_set(readme_keys("## Top level")), read.at("the scene"));
  EXPECT_EQ(as_set(readme_keys("## Entities")), flattened(read, "entities", {"transform", "rigid_body"}));
  EXPECT_EQ(as_set(readme_keys("### Materials")), read.at("materials.*"));
  EXPECT_EQ(as_set(readme_keys("## Hand")), flattened(read, "hand", {"tracker"}));
  EXPECT_EQ(as_set(readme_keys("## Glove")), read.at("glove"));
  EXPECT_EQ(as_set(readme_keys("## Devices")), read.at("devices"));
  EXPECT_EQ(as_set(readme_keys("## Loop")), flattened(read, "loop", {"watchdog", "realtime"}));
  EXPECT_EQ(as_set(readme_keys("## Outputs")), flattened(read, "outputs", {"dds"}));
  EXPECT_EQ(as_set(readme_keys("## Script")), read.at("script.*"));
}

TEST(ReadmeSchema, CollidersAreEngineContactsShapes) {
  const auto& rows = readme().at("### Colliders");
  ASSERT_EQ(rows.size(), contact::kShapes.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    const contact::ShapeDecl& shape = contact::kShapes[i];
    EXPECT_EQ(unquote(rows[i].at(0)), shape.name);
    // every key of the shape is named in its row (as `key` or `key: ...`), no key of another shape is
    const std::string& text = rows[i].at(1);
    for (const contact::ShapeParamDecl& p : contact::kShapeParams) {
      const bool named = text.find(std::string("`") + p.key + "`") != std::string::npos ||
                         text.find(std::string("`") + p.key + ":") != std::string::npos;
      EXPECT_EQ(named, contact::uses(shape.type, p.param)) << shape.name << " / " << p.key;
      if (named && p.default_value) {
        EXPECT_NE(text.find(std::string("default ") + p.default_value), std::string::npos)
            << shape.name << " / " << p.key;
      }
    }
  }
  const Row* body = readme_row("## Entities", "rigid_body.type");
  ASSERT_TRUE(body);
  EXPECT_EQ(alternatives(body->at(1)), names(contact::kMotionNames));
  EXPECT_EQ(unquote(body->at(2)), contact::kMotionNames[0]);
}

TEST(ReadmeSchema, EnumsAndDefaultsAreTheParsers) {
  const SceneSpec s = test::parse("format: hapticd-scene/1\ndevices:\n  - {finger: index}\nmaterials:\n  m: {}\n");
  auto number = [](const Row* r) { return r ? std::stod(unquote(r->at(2))) : -1.0; };
  auto text = [](const Row* r) { return r ? unquote(r->at(2)) : std::string("?"); };

  const Row* layout = readme_row("## Hand", "sensor_layout");
  ASSERT_TRUE(layout);
  EXPECT_EQ(alternatives(layout->at(1)), names(hand::kLayoutNames));
  EXPECT_EQ(text(layout), hand::layout_decl(s.hand.sensor_layout).name);
  EXPECT_EQ(text(readme_row("## Hand", "side")), s.hand.side == HandSide::kRight ? "right" : "left");
  EXPECT_DOUBLE_EQ(number(readme_row("## Hand", "hand_length_m")), s.hand.hand_length_m);
  EXPECT_DOUBLE_EQ(number(readme_row("## Hand", "hand_breadth_m")), s.hand.hand_breadth_m);

  const Material& m = s.materials.at("m");
  EXPECT_DOUBLE_EQ(number(readme_row("### Materials", "stiffness")), m.stiffness_N_m);
  EXPECT_DOUBLE_EQ(number(readme_row("### Materials", "damping")), m.damping_Ns_m);
  EXPECT_DOUBLE_EQ(number(readme_row("### Materials", "static_friction")), m.static_friction);

  EXPECT_DOUBLE_EQ(number(readme_row("## Devices", "max_force_n")), s.devices.at(0).max_force_N);
  EXPECT_EQ(text(readme_row("## Devices", "driver")), s.devices.at(0).driver.kind);
  EXPECT_EQ(text(readme_row("## Glove", "driver")), s.glove.driver.kind);

  const Row* clock = readme_row("## Loop", "clock");
  ASSERT_TRUE(clock);
  EXPECT_EQ(alternatives(clock->at(1)), names(kClockNames));
  EXPECT_EQ(text(clock), kClockNames[static_cast<size_t>(s.loop.clock)]);
  EXPECT_DOUBLE_EQ(number(readme_row("## Loop", "rate_hz")), s.loop.rate_hz);
  EXPECT_DOUBLE_EQ(number(readme_row("## Loop", "duration_s")), s.loop.duration_s);
  EXPECT_DOUBLE_EQ(number(readme_row("## Loop", "seed")), static_cast<double>(s.loop.seed));
  const Row* policy = readme_row("## Loop", "watchdog.policy");
  ASSERT_TRUE(policy);
  EXPECT_EQ(alternatives(policy->at(1)), names(kWatchdogPolicyNames));
  EXPECT_EQ(text(policy), kWatchdogPolicyNames[static_cast<size_t>(s.loop.watchdog.policy)]);
  EXPECT_DOUBLE_EQ(number(readme_row("## Loop", "watchdog.misses")), s.loop.watchdog.misses);
  EXPECT_DOUBLE_EQ(number(readme_row("## Loop", "watchdog.stable_s")), s.loop.watchdog.stable_s);
  EXPECT_DOUBLE_EQ(number(readme_row("## Loop", "watchdog.ramp_s")), s.loop.watchdog.ramp_s);
  EXPECT_DOUBLE_EQ(number(readme_row("## Loop", "watchdog.max_trips")), s.loop.watchdog.max_trips);
  EXPECT_DOUBLE_EQ(number(readme_row("## Loop", "realtime.priority")), s.loop.realtime.priority);
  EXPECT_DOUBLE_EQ(number(readme_row("## Loop", "realtime.cpu")), s.loop.realtime.cpu);
  EXPECT_DOUBLE_EQ(number(readme_row("## Loop", "realtime.stack_kib")), s.loop.realtime.stack_kib);
  EXPECT_EQ(text(readme_row("## Loop", "realtime.lock_memory")), s.loop.realtime.lock_memory ? "true" : "false");

  EXPECT_EQ(text(readme_row("## Outputs", "plots")), s.outputs.plots ? "true" : "false");
  EXPECT_EQ(text(readme_row("## Outputs", "dds.enabled")), s.outputs.dds.enabled ? "true" : "false");
  EXPECT_DOUBLE_EQ(number(readme_row("## Outputs", "dds.domain_id")), s.outputs.dds.domain_id);

  const Row* motion = readme_row("## Script", "motion");
  ASSERT_TRUE(motion);
  EXPECT_EQ(alternatives(motion->at(1)), names(kScriptMotionNames));
}

// How the README writes an option's type.
std::string type_text(const OptionDecl& d) {
  auto num = [](double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", x);
    return std::string(buf);
  };
  const bool bounded =
      d.lo != -std::numeric_limits<double>::infinity() || d.hi != std::numeric_limits<double>::infinity();
  const std::string range = bounded ? " in [" + num(d.lo) + ", " + num(d.hi) + "]" : "";
  const std::string unit = d.unit.empty() ? "" : ", " + d.unit;
  switch (d.type) {
    case OptionType::kBool:
      return "bool";
    case OptionType::kInteger:
      return "integer" + range;
    case OptionType::kNumber:
      return "number" + range + unit;
    case OptionType::kString:
      return "string";
    case OptionType::kNumbers:
      return std::to_string(d.count) + " numbers" + unit;
  }
  return "?";
}

// | driver | option | type | default | meaning |, one row per declared option, in declaration order.
void expect_driver_table(const std::string& heading, const std::vector<DriverDecl>& drivers) {
  std::vector<Row> want;
  std::string table;
  for (const DriverDecl& d : drivers) {
    for (const OptionDecl& o : d.options) {
      want.push_back({"`" + d.kind + "`", "`" + o.key + "`", type_text(o), o.default_value});
      table +=
          "| `" + d.kind + "` | `" + o.key + "` | " + type_text(o) + " | " + o.default_value + " | " + o.doc + " |\n";
    }
  }
  std::vector<Row> got;
  for (Row r : readme().at(heading)) {
    r.resize(4);
    got.push_back(r);
  }
  EXPECT_EQ(got, want) << "the table under '" << heading << "' should read (meanings may be reworded):\n" << table;
}

TEST(ReadmeSchema, DriverOptionsAreTheDriversDeclarations) {
  expect_driver_table("### Glove driver options", drivers::catalog().gloves);
  expect_driver_table("### Device driver options", drivers::catalog().devices);
}

}  // namespace
}  // namespace hapticd::scene
