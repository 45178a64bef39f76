// The collider shapes and body motions: one declaration, read by the contact world (Bullet shapes), the
// scene parser (which keys a `collider:` map takes), the scene summary and the scene README's table
// (tests/scene/readme_schema_test.cpp checks the README against this file).
//
// Adding a shape (say a cone): a ShapeType value, its kShapes row below (name, the parameters it reads,
// whether it may be dynamic), its case in contact_world.cpp, and its row in engine/scene/README.md.
// A shape that needs a parameter kind not listed in ShapeParam also needs that field in the parsers.
//
// Header-only and Bullet-free: engine/scene includes it without linking engine/contact.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "engine/core/math.h"

namespace hapticd::contact {

enum class ShapeType { kBox, kSphere, kCapsule, kCylinder, kPlane, kMesh };
enum class Motion { kStatic, kKinematic, kDynamic };

struct TriangleMesh {
  std::vector<Vec3> vertices_m;                   // collider frame
  std::vector<std::array<int32_t, 3>> triangles;  // counter-clockwise = outward
};

// The parameters a shape can take, each with its scene key (all lengths in m). A shape reads a subset.
enum class ShapeParam : uint32_t { kHalfExtents, kRadius, kHeight, kNormal, kOffset, kFile, kScale };

struct ShapeParamDecl {
  ShapeParam param;
  const char* key;            // in the scene's `collider:` map
  const char* type;           // as the scene README's colliders table writes it
  const char* default_value;  // nullptr = required
};

inline constexpr std::array<ShapeParamDecl, 7> kShapeParams = {{
    {ShapeParam::kHalfExtents, "half_extents", "[x, y, z] m, each > 0", nullptr},
    {ShapeParam::kRadius, "radius", "number > 0, m", nullptr},
    {ShapeParam::kHeight, "height", "number > 0, m", nullptr},
    {ShapeParam::kNormal, "normal", "[x, y, z], non-zero", "[0, 0, 1]"},
    {ShapeParam::kOffset, "offset", "number, m", "0"},
    {ShapeParam::kFile, "file", "path (OBJ or STL)", nullptr},
    {ShapeParam::kScale, "scale", "number > 0", "1"},
}};

constexpr uint32_t bit(ShapeParam p) { return 1u << static_cast<uint32_t>(p); }

struct ShapeDecl {
  ShapeType type;
  const char* name;  // the scene's `collider.type`
  uint32_t params;   // bit(ShapeParam) of every parameter it reads
  bool dynamic_ok;   // may belong to a dynamic body (Bullet simulates convex primitives only)
};

// Indexed by ShapeType.
inline constexpr std::array<ShapeDecl, 6> kShapes = {{
    {ShapeType::kBox, "box", bit(ShapeParam::kHalfExtents), true},
    {ShapeType::kSphere, "sphere", bit(ShapeParam::kRadius), true},
    {ShapeType::kCapsule, "capsule", bit(ShapeParam::kRadius) | bit(ShapeParam::kHeight), true},
    {ShapeType::kCylinder, "cylinder", bit(ShapeParam::kRadius) | bit(ShapeParam::kHeight), true},
    {ShapeType::kPlane, "plane", bit(ShapeParam::kNormal) | bit(ShapeParam::kOffset), false},
    {ShapeType::kMesh, "mesh", bit(ShapeParam::kFile) | bit(ShapeParam::kScale), false},
}};

inline constexpr std::array<const char*, kShapes.size()> kShapeNames = [] {
  std::array<const char*, kShapes.size()> names{};
  for (std::size_t i = 0; i < kShapes.size(); ++i) names[i] = kShapes[i].name;
  return names;
}();

constexpr const ShapeDecl& shape_decl(ShapeType t) { return kShapes[static_cast<std::size_t>(t)]; }
constexpr bool uses(ShapeType t, ShapeParam p) { return (shape_decl(t).params & bit(p)) != 0; }

// static: never moves; kinematic: moved by commands; dynamic: simulated. Indexed by Motion.
inline constexpr std::array<const char*, 3> kMotionNames = {"static", "kinematic", "dynamic"};

// Every row in ShapeType order: a missing or misplaced row fails to compile.
static_assert([] {
  for (std::size_t i = 0; i < kShapes.size(); ++i)
    if (static_cast<std::size_t>(kShapes[i].type) != i) return false;
  for (std::size_t i = 0; i < kShapeParams.size(); ++i)
    if (static_cast<std::size_t>(kShapeParams[i].param) != i) return false;
  return true;
}());

}  // namespace hapticd::contact
