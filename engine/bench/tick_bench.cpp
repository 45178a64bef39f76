#include "engine/bench/tick_bench.h"

#include <btBulletCollisionCommon.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "engine/bench/render_bench.h"
#include "engine/contact/contact_world.h"
#include "engine/core/error.h"
#include "engine/core/monotonic_clock.h"
#include "engine/loop/data.h"
#include "engine/loop/model.h"
#include "engine/loop/runner.h"
#include "engine/loop/step.h"
#include "engine/scene/scene.h"

namespace hapticd::bench {

namespace {

double us_between(std::uint64_t t0_ns, std::uint64_t t1_ns) { return static_cast<double>(t1_ns - t0_ns) * 1e-3; }

btVector3 bt(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

btTransform bt(const Pose& X) {
  const auto& R = X.linear();
  const btMatrix3x3 basis(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
  return btTransform(basis, bt(Vec3(X.translation())));
}

// The floor: the scene's colliders in a plain btCollisionWorld (dbvt broadphase, default dispatcher), the
// shapes the contact world uses (same margins), queried with contactTest by a sphere per fingertip.
class BulletFloor {
 public:
  BulletFloor(const std::vector<contact::ColliderDesc>& colliders, const contact::WorldParams& params)
      : dispatcher_(&config_), world_(&dispatcher_, &broadphase_, &config_) {
    meshes_.reserve(colliders.size());
    for (const contact::ColliderDesc& c : colliders) {
      shapes_.push_back(make_shape(c, params));
      auto obj = std::make_unique<btCollisionObject>();
      obj->setCollisionShape(shapes_.back().get());
      obj->setWorldTransform(bt(c.X_WC));
      world_.addCollisionObject(obj.get());
      objects_.push_back(std::move(obj));
    }
    world_.updateAabbs();
  }
  BulletFloor(const BulletFloor&) = delete;
  BulletFloor& operator=(const BulletFloor&) = delete;
  ~BulletFloor() {
    for (auto& o : objects_) world_.removeCollisionObject(o.get());
  }

  // the moving bodies where the contact world has them now (not timed: a renderer's dynamics step does it)
  void sync(const contact::ContactWorld& w) {
    for (int i = 0; i < w.first_spawn_slot(); ++i) {  // the scene's colliders (the bench spawns none)
      if (w.motion(i) == contact::Motion::kStatic) continue;
      objects_[static_cast<size_t>(i)]->setWorldTransform(bt(w.pose(i)));
      world_.updateSingleAabb(objects_[static_cast<size_t>(i)].get());
    }
  }

  // contact points of a sphere (centre, radius) with the world
  int contacts(const Vec3& c_W, double radius_m) {
    sphere_.setUnscaledRadius(radius_m);
    probe_.setCollisionShape(&sphere_);
    probe_.setWorldTransform(btTransform(btMatrix3x3::getIdentity(), bt(c_W)));
    Count cb;
    world_.contactTest(&probe_, cb);
    return cb.n;
  }

 private:
  struct Count : btCollisionWorld::ContactResultCallback {
    int n = 0;
    btScalar addSingleResult(btManifoldPoint&, const btCollisionObjectWrapper*, int, int,
                             const btCollisionObjectWrapper*, int, int) override {
      ++n;
      return 0;
    }
  };
  struct MeshArrays {
    std::vector<double> vertices;
    std::vector<int> indices;
    std::unique_ptr<btTriangleIndexVertexArray> array;
  };

  std::unique_ptr<btCollisionShape> make_shape(const contact::ColliderDesc& d, const contact::WorldParams& params) {
    switch (d.shape) {
      case contact::ShapeType::kBox: {
        auto s = std::make_unique<btBoxShape>(bt(d.half_extents_m));
        s->setMargin(std::min(params.margin_m, d.half_extents_m.minCoeff() * 0.5));
        return s;
      }
      case contact::ShapeType::kSphere:
        return std::make_unique<btSphereShape>(d.radius_m);
      case contact::ShapeType::kCapsule:
        return std::make_unique<btCapsuleShapeZ>(d.radius_m, d.height_m);
      case contact::ShapeType::kCylinder: {
        auto s = std::make_unique<btCylinderShapeZ>(btVector3(d.radius_m, d.radius_m, 0.5 * d.height_m));
        s->setMargin(std::min(params.margin_m, 0.25 * std::min(d.radius_m, d.height_m)));
        return s;
      }
      case contact::ShapeType::kPlane:
        return std::make_unique<btStaticPlaneShape>(bt(d.normal.normalized()), d.offset_m / d.normal.norm());
      case contact::ShapeType::kMesh:
        break;
    }
    MeshArrays& m = meshes_.emplace_back();
    for (const Vec3& v : d.mesh.vertices_m) m.vertices.insert(m.vertices.end(), {v.x(), v.y(), v.z()});
    for (const auto& t : d.mesh.triangles) m.indices.insert(m.indices.end(), {t[0], t[1], t[2]});
    btIndexedMesh part;
    part.m_numTriangles = static_cast<int>(m.indices.size() / 3);
    part.m_triangleIndexBase = reinterpret_cast<const unsigned char*>(m.indices.data());
    part.m_triangleIndexStride = 3 * sizeof(int);
    part.m_numVertices = static_cast<int>(m.vertices.size() / 3);
    part.m_vertexBase = reinterpret_cast<const unsigned char*>(m.vertices.data());
    part.m_vertexStride = 3 * sizeof(double);
    part.m_indexType = PHY_INTEGER;
    part.m_vertexType = PHY_DOUBLE;
    m.array = std::make_unique<btTriangleIndexVertexArray>();
    m.array->addIndexedMesh(part, PHY_INTEGER);
    auto s = std::make_unique<btBvhTriangleMeshShape>(m.array.get(), true, true);
    s->setMargin(0.0);
    return s;
  }

  btDefaultCollisionConfiguration config_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  btCollisionWorld world_;
  std::vector<MeshArrays> meshes_;  // reserved: Bullet keeps pointers into them
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btCollisionObject>> objects_;
  btSphereShape sphere_{0.01};
  btCollisionObject probe_;
};

// timed parts, in RunResult order: read glove, the pipeline's stages, write devices, snapshot
constexpr int kPartReadGlove = 0, kPartFirstStage = 1, kPartWriteDevices = 1 + loop::kNumTimedStages,
              kPartSnapshot = kPartWriteDevices + 1, kNumParts = kPartSnapshot + 1;

// The snapshot hand-off as the recorder does it on the loop thread (every column evaluated into one
// preallocated row; the recorder's ring and writer thread left out), timing itself: the runner's own
// snapshot time also covers the measuring sink after it.
class SnapshotSink final : public loop::TickSink {
 public:
  explicit SnapshotSink(const loop::Model& m) : row_(m.columns.size()) {}
  void on_tick(const loop::Model& m, const loop::Data&) noexcept override;
  double last_us = 0.0;

 private:
  std::vector<double> row_;
};

void SnapshotSink::on_tick(const loop::Model& m, const loop::Data& d) noexcept {
  const std::uint64_t t0 = monotonic_ns();
  for (std::size_t i = 0; i < row_.size(); ++i) row_[i] = m.columns[i].get(d, m.columns[i].arg);
  last_us = us_between(t0, monotonic_ns());
}

// Every timed tick's parts (preallocated), each summed over the hands, and the floor.
struct Measure {
  Measure(const loop::Model& m, int warmup_ticks, int ticks)
      : floor_world(m.render.colliders, m.render.world),
        warmup(warmup_ticks),
        parts(kNumParts, std::vector<double>(static_cast<size_t>(ticks))),
        tick(static_cast<size_t>(ticks)),
        floor(static_cast<size_t>(ticks)) {}
  BulletFloor floor_world;
  std::int64_t warmup;
  std::vector<std::vector<double>> parts;
  std::vector<double> tick, floor;
  std::int64_t contacts = 0, floor_contacts = 0;
};

// One hand's share of a tick into the Measure: its parts, its fingertips' contacts, its fingertips'
// floor queries. The first hand's sink syncs the floor world (the hands share the world); the last hand's
// writes the tick (the runner's compute time plus every hand's snapshot).
class MeasureSink final : public loop::TickSink {
 public:
  MeasureSink(Measure& out, const SnapshotSink& snap, bool first, bool last)
      : out_(out), snap_(snap), first_(first), last_(last) {}

  void on_tick(const loop::Model& m, const loop::Data& d) noexcept override {
    const auto i = static_cast<std::int64_t>(d.tick) - out_.warmup;
    if (i < 0 || i >= static_cast<std::int64_t>(out_.tick.size())) return;
    const auto k = static_cast<size_t>(i);
    const loop::StageTimes& st = d.timing.stages;
    out_.parts[kPartReadGlove][k] += st.read_glove_us;
    for (int s = 0; s < loop::kNumTimedStages; ++s)
      out_.parts[static_cast<size_t>(kPartFirstStage + s)][k] += st.stage_us[static_cast<size_t>(s)];
    out_.parts[kPartWriteDevices][k] += st.write_devices_us;
    out_.parts[kPartSnapshot][k] += snap_.last_us;
    if (last_) out_.tick[k] = d.timing.duration_us + out_.parts[kPartSnapshot][k];
    for (const auto& o : d.render.out) out_.contacts += o.contact ? 1 : 0;

    if (first_) out_.floor_world.sync(*d.render.world);
    const double radius_m = m.render.model.params.tip_radius_m;
    const std::uint64_t t0 = monotonic_ns();
    for (int f = 0; f < kNumFingers; ++f)
      if (m.render.active[static_cast<size_t>(f)])
        out_.floor_contacts += out_.floor_world.contacts(d.render.in[static_cast<size_t>(f)].p_W_tip, radius_m);
    out_.floor[k] += us_between(t0, monotonic_ns());
  }

 private:
  Measure& out_;
  const SnapshotSink& snap_;
  bool first_, last_;
};

PartStats stats(std::string name, std::vector<double> v) {
  std::sort(v.begin(), v.end());
  auto pct = [&](double q) { return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1))]; };
  PartStats s;
  s.name = std::move(name);
  s.median_us = pct(0.5);
  s.p99_us = pct(0.99);
  s.max_us = v.back();
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean_us = sum / static_cast<double>(v.size());
  return s;
}

// what the runner's stage timing adds per tick: 2 clock reads for each of the 15 parts (the cheapest of
// 30 batches of 1000 reads: a batch the scheduler interrupted says nothing about the reads)
double timing_hook_us() {
  constexpr int kBatches = 30, kReads = 1000;
  double best_us = 0.0;
  for (int b = 0; b < kBatches; ++b) {
    const std::uint64_t t0 = monotonic_ns();
    std::uint64_t last = t0;
    for (int i = 0; i < kReads; ++i) last = monotonic_ns();
    const double us = us_between(t0, last) / kReads;
    if (b == 0 || us < best_us) best_us = us;
  }
  return best_us * 2 * (loop::kNumTimedStages + 3);
}

}  // namespace

namespace {
// The scene's hand `index` replaying `glove_raw`, with the bench's filter, on the offline clock.
scene::SceneSpec bench_hand(const scene::SceneSpec& spec, int index, const std::string& glove_raw,
                            const std::string& filter) {
  scene::SceneSpec h = scene::one_hand(spec, index);
  h.glove.driver.kind = "replay";
  h.glove.driver.argument = glove_raw;
  h.glove.driver.text = "replay:" + glove_raw;
  if (!filter.empty() && filter != h.filter.name) {
    h.filter.name = filter;
    h.filter.params = {};  // the scene's parameters belong to its own filter
  }
  h.loop.clock = scene::ClockKind::kOffline;
  return h;
}

// A one-hand scene's hand again as the other side (two hands in a one-hand scene): mirrored across the
// world's x-z plane, so that it reaches the mirror image of what the first hand reaches.
scene::SceneSpec mirrored_hand(scene::SceneSpec h) {
  h.hand.side = h.hand.side == HandSide::kRight ? HandSide::kLeft : HandSide::kRight;
  h.hand.X_WA.p_m.y() = -h.hand.X_WA.p_m.y();
  h.hand.calibration_file.clear();  // a calibration belongs to one hand
  return h;
}
}  // namespace

TickBenchResult run_tick_bench(const TickBenchConfig& o) {
  const scene::SceneSpec spec = scene::load_scene(o.scene, {.drivers = o.drivers});
  if (o.hands < 1 || o.hands > loop::kMaxHands) throw InputError("bench tick: --hands must be 1 or 2");
  if (!o.open_replay) throw InputError("bench tick: no replay driver given (TickBenchConfig::open_replay)");
  std::vector<std::unique_ptr<loop::Model>> models;
  std::vector<std::unique_ptr<glove::GloveDriver>> gloves;
  for (int h = 0; h < o.hands; ++h) {
    const std::string& raw = h == 0 || o.second_glove_raw.empty() ? o.glove_raw : o.second_glove_raw;
    const scene::SceneSpec hs =
        h < spec.hand_count() ? bench_hand(spec, h, raw, o.filter) : mirrored_hand(bench_hand(spec, 0, raw, o.filter));
    auto m = std::make_unique<loop::Model>(loop::compile(hs));
    if (!m->hand_tracked) throw InputError(o.scene + ": bench tick needs a hand with sensors (hand.sensor_layout)");
    add_default_devices(*m);
    gloves.push_back(o.open_replay(raw, m->loop.rate_hz));
    gloves.back()->start();
    if (const auto ranges = gloves.back()->sensor_ranges()) m->fusion.ranges = *ranges;  // decode as recorded
    models.push_back(std::move(m));
  }
  std::vector<const loop::Model*> model_ptrs;
  for (const auto& m : models) model_ptrs.push_back(m.get());
  std::vector<loop::Data> data = loop::make_data(model_ptrs);
  const loop::Model& m = *models[0];

  Measure measure(m, o.warmup, o.ticks);
  std::vector<std::unique_ptr<SnapshotSink>> snaps;
  std::vector<std::unique_ptr<MeasureSink>> measures;
  std::vector<std::array<loop::TickSink*, 2>> sinks(models.size());
  std::vector<loop::Drivers> drivers(models.size());
  std::vector<loop::HandRun> runs;
  for (size_t h = 0; h < models.size(); ++h) {
    snaps.push_back(std::make_unique<SnapshotSink>(*models[h]));
    measures.push_back(std::make_unique<MeasureSink>(measure, *snaps.back(), h == 0, h + 1 == models.size()));
    sinks[h] = {snaps.back().get(), measures.back().get()};
    drivers[h].glove = gloves[h].get();  // no device drivers: write devices is the loop over none
    runs.push_back({models[h].get(), &data[h], &drivers[h], sinks[h]});
  }
  loop::RunOptions ro;
  ro.ticks = static_cast<std::uint64_t>(o.warmup) + static_cast<std::uint64_t>(o.ticks);
  ro.stage_timing = true;
  ro.parallel_hands = o.parallel_hands && loop::parallel_hands_by_default(loop::ClockKind::kOffline);
  loop::Runner runner(m);
  const loop::RunResult run = runner.run(runs, loop::default_pipeline(), ro);
  for (const auto& g : gloves) g->stop();
  if (run.ticks != ro.ticks) throw RuntimeFailure("bench tick: the run stopped early");

  TickBenchResult r;
  r.scene = spec.name;
  r.filter = !o.filter.empty() ? o.filter : spec.filter.name;
  r.hands = o.hands;
  r.parallel_hands = run.parallel_hands;
  if (run.ticks > 0) r.worker_share = static_cast<double>(run.worker_jobs) / (2.0 * static_cast<double>(run.ticks));
  for (const auto& hm : models) {
    r.sensors += hm->fusion.sensor_count;
    for (bool a : hm->render.active) r.fingertips += a ? 1 : 0;
    r.devices += hm->device.count;
  }
  r.colliders = data[0].render.world->first_spawn_slot();  // the scene's (not the empty spawn slots)
  r.triangles = data[0].render.world->num_triangles();
  r.ticks = o.ticks;
  r.contacts_per_tick = static_cast<double>(measure.contacts) / o.ticks;
  r.floor_contacts_per_tick = static_cast<double>(measure.floor_contacts) / o.ticks;
  const loop::Pipeline p = loop::default_pipeline();
  std::vector<std::string> names{"read_glove"};
  for (int i = 0; i < loop::kNumTimedStages; ++i) names.emplace_back(loop::pipeline_stage(p, i).name);
  names.emplace_back("write_devices");
  names.emplace_back("snapshot");
  int proxies = -1;
  for (int i = 0; i < kNumParts; ++i) {
    r.parts.push_back(stats(names[static_cast<size_t>(i)], measure.parts[static_cast<size_t>(i)]));
    r.parts_sum_mean_us += r.parts.back().mean_us;
    if (names[static_cast<size_t>(i)] == "proxies_and_force_law") proxies = i;
  }
  r.tick = stats("tick", measure.tick);
  r.floor = stats("floor", measure.floor);
  if (proxies >= 0 && r.floor.median_us > 0)
    r.render_over_floor = r.parts[static_cast<size_t>(proxies)].median_us / r.floor.median_us;
  r.timing_hook_us = timing_hook_us() * o.hands;
  return r;
}

}  // namespace hapticd::bench
