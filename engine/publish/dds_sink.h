// The loop's DDS sink: at the end of every tick it copies Data into a Snapshot and offers it to the
// Publisher (a lock-free latest-value handoff: never blocks the loop); it also owns the queues that carry
// validated client commands into the loop and their "applied at tick N" acknowledgements back out.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/spsc_ring.h"
#include "engine/loop/command.h"
#include "engine/loop/runner.h"
#include "engine/publish/publisher.h"

namespace hapticd::scene {
struct SceneSpec;
}

namespace hapticd::publish {

// The scene's outputs.dds section as publisher settings (InputError on an unknown topic rate key).
PublishConfig publish_config_from_scene(const scene::SceneSpec& spec);
// What client commands are checked against: this hand, the scene's entities and which are kinematic.
ValidationContext validation_from_scene(const scene::SceneSpec& spec);

class DdsSink final : public loop::TickSink {
 public:
  DdsSink(const loop::Model& m, PublishConfig config, ValidationContext validation);
  ~DdsSink() override;

  void start() { publisher_.start(); }
  void stop() noexcept { publisher_.stop(); }

  loop::CommandQueue* commands() { return &commands_; }
  void on_tick(const loop::Model& m, const loop::Data& d) noexcept override;
  PublisherStats stats() const { return publisher_.stats(); }

 private:
  bool enqueue(const ClientCommand& c);                 // publisher thread → loop
  bool poll_applied(CommandApplied& out);               // publisher thread ← loop
  std::string prepare(ClientCommand& c) const;          // publisher thread: a spawned mesh from its file
  ValidationContext with_prepare(ValidationContext v);  // v, with prepare() as its prepare hook
  // on_tick's parts (loop thread)
  void acknowledge_commands(const loop::Model& m, const loop::Data& d) noexcept;
  void fill_hand(const loop::Model& m, const loop::Data& d, HandSnapshot& h) noexcept;
  void fill_scene(const loop::Model& m, const loop::Data& d) noexcept;
  void queue_events(const loop::Data& d) noexcept;

  std::vector<std::string> joint_name_text_;  // hand::joint_name(j), NUL-terminated
  std::vector<const char*> joint_names_;
  loop::CommandQueue commands_;
  SpscRing<CommandApplied> applied_;
  // commands queued and acknowledgements taken (publisher thread only): at most kAppliedQueueSize in
  // flight, so the loop always has room for an acknowledgement and every command gets its status
  uint64_t queued_ = 0, acked_ = 0;
  int first_named_material_ = 0;             // render::Compiled::first_named_material
  int scene_entities_ = 0;                   // the scene's entities: spawn slots are numbered after them
  std::filesystem::path scene_dir_;          // spawned meshes' files are relative to it
  std::vector<std::string> material_names_;  // render::Compiled::material_names (scene_state's names)
  std::unique_ptr<Snapshot> snapshot_;       // filled on the loop thread, preallocated
  Publisher publisher_;
};

}  // namespace hapticd::publish
