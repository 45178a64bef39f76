// The DDS publisher: a thread of its own that takes the loop's latest snapshot (never blocking the loop)
// and writes it on the project's topics and the ROS 2-compatible ones; it also reads client commands,
// validates them and queues the valid ones for the loop. Cyclone DDS stays inside this module.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "engine/core/latest_value.h"
#include "engine/core/spsc_ring.h"
#include "engine/publish/command.h"
#include "engine/publish/snapshot.h"

namespace hapticd::publish {

// Topic names (DDS). ROS 2 sees rt/x as /x.
inline constexpr const char* kHandStateTopic = "hapticd/hand_state";
inline constexpr const char* kSceneStateTopic = "hapticd/scene_state";
inline constexpr const char* kCommandTopic = "hapticd/command";
inline constexpr const char* kCommandStatusTopic = "hapticd/command_status";
inline constexpr const char* kTfTopic = "rt/tf";
inline constexpr const char* kJointStatesTopic = "rt/hapticd/joint_states";
inline constexpr const char* kEventsTopic = "hapticd/events";
// rt/hapticd/<finger>/wrench for each finger with contact output

// Contact and grasp events in flight from the loop to the publisher thread, and kept by the events
// writer for clients that join late (transient-local history).
inline constexpr size_t kEventQueueSize = 1024;
inline constexpr int kEventHistory = 256;

// Commands remembered for dedupe: far more than can be pending at once (the loop's queue holds 64).
inline constexpr size_t kCommandLedgerSize = 1024;
// Command samples the server's reader holds before the clients' writers must wait (keep all, reliable).
inline constexpr int kCommandSamplesMax = 4096;

struct PublishConfig {
  bool enabled = false;
  int domain_id = -1;             // -1: ROS_DOMAIN_ID from the environment if set, else Cyclone's default (0)
  double hand_state_hz = 1000.0;  // at most the loop rate: one sample per tick
  double scene_state_hz = 100.0;
  double ros_hz = 100.0;  // rt/tf, rt/hapticd/joint_states, rt/hapticd/<finger>/wrench
  // The ROS topics paced by the wall clock (each tick's stamp), so a real-time loop that slips still
  // gives ros_hz; false: by scene time (offline runs, where wall time means nothing). hapticd run sets
  // it from the loop's clock.
  bool ros_on_wall_clock = false;
  double deadline_s = 0.1;          // offered deadline of hand_state (clients can detect a stalled server)
  double liveliness_lease_s = 0.5;  // hand_state and scene_state writers: automatic liveliness
  // The participant's lease: after a crash every reader (the rt/ topics too, which offer no liveliness of
  // their own) drops the server's writers when it expires. Cyclone's default is 10 s.
  double participant_lease_s = 1.0;
  // Client commands: a token bucket per client_id, in scene time. Beyond it a command is answered
  // "dropped: rate limit ..." and never queued (the loop applies at most 32 commands per tick in all).
  double command_rate_hz = 1000.0;  // sustained, per client
  double command_burst = 64.0;      // commands a client may send at once after a pause
};

// Paces a topic at period_s on the caller's clock (seconds): due at most once per period and, after a
// gap, once, then on the period again (no burst to catch up). A clock stepped back by more than two
// periods (the wall clock set back) starts the pacing again rather than going silent.
struct RateGate {
  double period_s = 0.01;
  double next_s = -1e300;
  bool due(double now_s) noexcept {
    constexpr double kSlack_s = 1e-6;                     // tolerate the float error of sim time
    if (next_s - now_s > 2.0 * period_s) next_s = now_s;  // the clock went back
    if (now_s + kSlack_s < next_s) return false;
    next_s = next_s + period_s > now_s + 0.5 * period_s ? next_s + period_s : now_s + 0.5 * period_s;
    return true;
  }
};

struct PublisherStats {
  uint64_t hand_samples = 0, scene_samples = 0, ros_samples = 0;
  uint64_t commands_received = 0, commands_rejected = 0, commands_queued = 0;
  uint64_t commands_duplicate = 0;     // resends of a command already seen: not queued again, its status resent
  uint64_t commands_rate_limited = 0;  // answered "dropped: rate limit ..." (counted in commands_rejected too)
  uint64_t statuses_sent = 0;          // every status written, resends included
  uint64_t write_errors = 0;
  uint64_t events_sent = 0;     // contact and grasp events written on hapticd/events
  uint64_t events_dropped = 0;  // events the loop could not queue (the publisher thread fell 1024 behind)
};

class Publisher {
 public:
  // enqueue: hands a validated command to the loop (returns false when its queue is full).
  using CommandEnqueue = std::function<bool(const ClientCommand&)>;
  // applied: polled by the publisher thread for the loop's acknowledgements (returns false when empty).
  using AppliedPoll = std::function<bool(CommandApplied&)>;

  Publisher(PublishConfig config, ValidationContext validation, CommandEnqueue enqueue, AppliedPoll applied);
  ~Publisher();
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  void start();          // creates the DDS entities and the thread; throws RuntimeFailure with Cyclone's reason
  void stop() noexcept;  // joins the thread and deletes the participant (clients see liveliness lost)

  // Real-time side, called once per tick by the loop: never blocks, locks or allocates.
  void offer(const Snapshot& snapshot) noexcept { latest_.publish(snapshot); }
  // Real-time side: queues one contact or grasp event (call before offer() of the same tick); never blocks.
  void offer_event(const EventSnapshot& event) noexcept {
    if (!events_.try_push(event)) events_dropped_.fetch_add(1, std::memory_order_relaxed);
  }

  PublisherStats stats() const;

 private:
  struct Dds;  // Cyclone entities and preallocated samples
  void run() noexcept;
  void set_joint_names(const HandSnapshot& h) noexcept;
  void write_hand(const HandSnapshot& h, int hand) noexcept;  // hand: index into hand_ids_
  void write_scene(const SceneSnapshot& s) noexcept;
  void write_ros(const Snapshot& snap, int hands) noexcept;
  void write_events() noexcept;
  void serve_commands() noexcept;
  int client_slot(const char* client_id);
  bool take_token(int slot) noexcept;  // the client's rate limit: false when it has no command left now
  void send_status(const char* client_id, uint32_t command_id, bool accepted, const char* reason,
                   uint64_t tick) noexcept;
  void count_write(int32_t rc) noexcept;

  PublishConfig config_;
  ValidationContext validation_;
  CommandEnqueue enqueue_;
  AppliedPoll applied_;
  std::vector<std::string> hand_ids_;  // the hands served: validation_.hand_id, then other_hand_id if any
  LatestValue<Snapshot> latest_;
  SpscRing<EventSnapshot> events_{kEventQueueSize};
  std::unique_ptr<Dds> dds_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  CommandLedger ledger_{kCommandLedgerSize};  // recent commands and their answers (publisher thread only)
  struct Client {
    std::string id;
    double tokens = 0.0;  // commands it may send now (token bucket of command_rate_hz, command_burst)
    double refilled_s = 0.0;
  };
  std::vector<Client> clients_;  // client ids seen, indexed by ClientCommand::client_slot (publisher thread only)
  double now_s_ = 0.0;           // scene time of the newest snapshot (publisher thread only)
  std::string rate_limit_reason_;
  std::atomic<uint64_t> hand_samples_{0}, scene_samples_{0}, ros_samples_{0};
  std::atomic<uint64_t> commands_received_{0}, commands_rejected_{0}, commands_queued_{0}, write_errors_{0};
  std::atomic<uint64_t> commands_duplicate_{0}, commands_rate_limited_{0}, statuses_sent_{0};
  std::atomic<uint64_t> events_sent_{0}, events_dropped_{0};
};

}  // namespace hapticd::publish
