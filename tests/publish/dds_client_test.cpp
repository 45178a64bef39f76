// The publisher against the external Python client (engine/publish/python/hapticd_client.py), on loopback.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <iterator>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <dds/dds.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "engine/hand/kinematics.h"
#include "engine/publish/publisher.h"
#include "geometry_msgs/msg/Geometry.h"
#include "hapticd/HandState.h"
#include "sensor_msgs/msg/JointState.h"
#include "tf2_msgs/msg/TFMessage.h"

namespace hapticd::publish {
namespace {

// the last is longer than the 24 characters hand_state once cut names to
const char* const kJointNames[] = {"index_mcp_flexion", "index_pip_flexion", "middle_intermediate_flexion"};
const char* const kLongObjectName = "a_kinematic_object_whose_name_is_longer_than_the_sixty_four_bytes_of_old";

void pin_dds_to_loopback() {
  setenv("CYCLONEDDS_URI",
         "<General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/></Interfaces></General>", 1);
}

// A domain of this test process's own, so tests running side by side (ctest -j) never see each other.
int test_domain() { return 1 + static_cast<int>(getpid() % 200); }

std::string client_command(const std::string& args) {
  const char* src = std::getenv("HAPTICD_SOURCE_DIR");
  return std::string(HAPTICD_PYTHON) + " " + (src ? src : ".") + "/engine/publish/python/hapticd_client.py --domain " +
         std::to_string(test_domain()) + " " + args;
}

// Runs a command in the background and collects its stdout and exit status.
class Child {
 public:
  explicit Child(const std::string& cmd) {
    thread_ = std::thread([this, cmd] {
      FILE* f = popen((cmd + " 2>&1").c_str(), "r");
      char buf[4096];
      while (f != nullptr && fgets(buf, sizeof buf, f) != nullptr) {
        std::lock_guard<std::mutex> lock(mutex_);
        out_ += buf;
      }
      status_ = f != nullptr ? pclose(f) : -1;
      done_ = true;
    });
  }
  ~Child() { join(); }
  void join() {
    if (thread_.joinable()) thread_.join();
  }
  bool done() const { return done_; }
  const std::string& out() const { return out_; }  // after join()
  // While it runs: whether its output so far contains `text`.
  bool printed(const std::string& text) {
    std::lock_guard<std::mutex> lock(mutex_);
    return out_.find(text) != std::string::npos;
  }
  int exit_code() const { return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1; }

 private:
  std::thread thread_;
  std::mutex mutex_;
  std::string out_;
  int status_ = -1;
  std::atomic<bool> done_{false};
};

double json_number(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\": ");
  if (at == std::string::npos) return std::nan("");
  return std::atof(json.c_str() + at + key.size() + 4);
}

int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// A world pose of OpenXR joint j for the fake snapshot: each joint elsewhere and turned differently, so that a
// transform sent relative to the wrong parent (or not relative at all) shows.
PoseSnapshot fake_xr_pose_W(int j) {
  PoseSnapshot X_WJ;
  X_WJ.p_W = Vec3(0.1 + 0.01 * j, 0.2 - 0.005 * j, 0.3 + 0.002 * j * j);
  X_WJ.q_W = Quat(Eigen::AngleAxisd(0.1 + 0.2 * j, Vec3(1.0, j % 3, 0.5).normalized()));
  return X_WJ;
}

// The left hand's (two-hand tests): the right hand's poses, 1 m further along y.
PoseSnapshot left_xr_pose_W(int j) {
  PoseSnapshot X_WJ = fake_xr_pose_W(j);
  X_WJ.p_W.y() += 1.0;
  return X_WJ;
}

// A stand-in for the loop: offers a snapshot every millisecond and applies queued commands.
struct FakeLoop {
  Publisher* publisher = nullptr;
  std::mutex mutex;  // test-side only: the real loop uses its lock-free command queue
  std::deque<ClientCommand> queued;
  std::deque<CommandApplied> applied;
  std::atomic<bool> stop{false};
  Vec3 last_object_p = Vec3::Zero();
  int applied_count = 0;  // commands the loop took (under mutex)

  int hands = 1;  // 2: a left hand beside the right one, its poses 1 m further along y

  void run(double seconds) {
    auto snap = std::make_unique<Snapshot>();
    snap->hand_count = hands;
    if (hands == 2) {
      HandSnapshot& left = snap->hands[1];
      left.side = HandSide::kLeft;
      left.joint_count = 3;
      left.joint_names = kJointNames;
      left.hand_valid = true;
      for (int j = 0; j < kOpenXrJointCount; ++j) left.openxr_pose[static_cast<size_t>(j)] = left_xr_pose_W(j);
      left.palm.p_W = Vec3(0.1, 1.2, 0.3);
      left.fingertips[1].f_W_n = Vec3(0, 0, 0.7);
      left.joint_angles_rad = {-0.5, -0.25, -0.125};
    }
    snap->hands[0].joint_count = 3;
    snap->scene.object_count = 1;
    snap->scene.objects[0].name = kLongObjectName;
    snap->hands[0].joint_names = kJointNames;
    snap->hands[0].hand_valid = true;
    for (int j = 0; j < kOpenXrJointCount; ++j) snap->hands[0].openxr_pose[static_cast<size_t>(j)] = fake_xr_pose_W(j);
    // the watchdog's case: a force is rendered but the devices are held neutral
    snap->hands[0].fingertips[1].f_W_n = Vec3(0, 0, 1.5);
    snap->hands[0].devices_neutral = true;
    snap->hands[0].safety_faults = 2;
    const auto t0 = std::chrono::steady_clock::now();
    for (uint64_t tick = 0; !stop && tick < static_cast<uint64_t>(seconds * 1000); ++tick) {
      std::this_thread::sleep_until(t0 + std::chrono::microseconds(1000 * tick));
      {
        std::lock_guard<std::mutex> lock(mutex);
        for (int n = 0; n < 32 && !queued.empty(); ++n) {  // as the loop: at most 32 commands per tick
          const ClientCommand c = queued.front();
          queued.pop_front();
          if (c.kind == CommandKind::kSetObjectPose) last_object_p = c.p_W;
          ++applied_count;
          CommandApplied a;
          a.command_id = c.command_id;
          a.client_slot = c.client_slot;
          a.tick = tick;
          applied.push_back(a);
        }
      }
      snap->hands[0].tick = tick;
      snap->hands[0].time_s = static_cast<double>(tick) * 1e-3;
      snap->hands[0].stamp_ns = wall_ns();
      snap->hands[0].joint_angles_rad[0] = 0.25;
      snap->hands[0].joint_angles_rad[1] = static_cast<double>(tick % 100) * 0.01;
      snap->hands[0].palm.p_W = Vec3(0.1, 0.2, 0.3);
      publisher->offer(*snap);
    }
  }
};

class DdsClientTest : public ::testing::Test {
 protected:
  static constexpr double kRateHz = 200.0;
  virtual ValidationContext validation() const {
    ValidationContext v;
    v.object_names = {"cup"};
    return v;
  }
  void SetUp() override {
    pin_dds_to_loopback();
    const ValidationContext v = validation();
    PublishConfig c;
    c.enabled = true;
    c.domain_id = test_domain();
    c.command_rate_hz = kRateHz;  // below the default, so that a flood from a slow (ASan) client still exceeds it
    publisher_ = std::make_unique<Publisher>(
        c, v,
        [this](const ClientCommand& cmd) {
          std::lock_guard<std::mutex> lock(loop_.mutex);
          loop_.queued.push_back(cmd);
          return true;
        },
        [this](CommandApplied& out) {
          std::lock_guard<std::mutex> lock(loop_.mutex);
          if (loop_.applied.empty()) return false;
          out = loop_.applied.front();
          loop_.applied.pop_front();
          return true;
        });
    loop_.publisher = publisher_.get();
    publisher_->start();
  }
  FakeLoop loop_;
  std::unique_ptr<Publisher> publisher_;
};

TEST_F(DdsClientTest, PythonClientReceivesTheHandStateStream) {
  Child watch(client_command("watch --seconds 4 --json"));
  loop_.run(5.0);
  watch.join();
  ASSERT_EQ(watch.exit_code(), 0) << watch.out();
  const double samples = json_number(watch.out(), "samples");
  const double rate = json_number(watch.out(), "rate_hz");
  std::printf("python client: %s", watch.out().c_str());
  // the client listens for ~4 s of a 1 kHz stream. This checks that it keeps receiving, not how fast:
  // with both cores busy it got 391 Hz, with load 14 on 2 cores 137 Hz (550 samples), unloaded about
  // 1 kHz; the speed figures come from tests/bench/dds/dds_bench.py
  EXPECT_GT(samples, 100) << watch.out();
  EXPECT_GT(rate, 0.0) << watch.out();
  EXPECT_NE(watch.out().find(
                "\"joint_names\": [\"index_mcp_flexion\", \"index_pip_flexion\", \"middle_intermediate_flexion\"]"),
            std::string::npos)
      << watch.out();
  EXPECT_NE(watch.out().find("\"palm\": [0.1, 0.2, 0.3]"), std::string::npos) << watch.out();
}

TEST_F(DdsClientTest, CommandsAreValidatedAndAppliedOrRejectedWithAReason) {
  std::thread loop([this] { loop_.run(30.0); });
  Child ok(client_command("send object cup 0.1 0.2 0.05 --command-id 11"));
  ok.join();
  Child unknown(client_command("send object table 0 0 0 --command-id 12"));
  unknown.join();
  Child nan(client_command("send wrist nan 0 0 --command-id 13"));
  nan.join();
  Child wrong_hand(client_command("send wrist 0 0 0 --hand left --command-id 14"));
  wrong_hand.join();
  loop_.stop = true;
  loop.join();

  EXPECT_EQ(ok.exit_code(), 0) << ok.out();
  EXPECT_NE(ok.out().find("\"accepted\": true"), std::string::npos) << ok.out();
  EXPECT_NE(ok.out().find("\"reason\": \"applied\""), std::string::npos) << ok.out();
  EXPECT_NEAR(loop_.last_object_p.y(), 0.2, 1e-12);

  EXPECT_EQ(unknown.exit_code(), 3) << unknown.out();
  EXPECT_NE(unknown.out().find("unknown object 'table'"), std::string::npos) << unknown.out();
  EXPECT_EQ(nan.exit_code(), 3) << nan.out();
  EXPECT_NE(nan.out().find("NaN"), std::string::npos) << nan.out();
  EXPECT_EQ(wrong_hand.exit_code(), 3) << wrong_hand.out();
  EXPECT_NE(wrong_hand.out().find("wrong hand 'left'"), std::string::npos) << wrong_hand.out();
  const PublisherStats s = publisher_->stats();
  EXPECT_EQ(s.commands_queued, 1u);
  EXPECT_EQ(s.commands_rejected, 3u);
}

// A client in C++ on a participant of its own: the command protocol without the Python client in between.
class CppClient {
 public:
  CppClient() {
    pp_ = dds_create_participant(static_cast<dds_domainid_t>(test_domain()), nullptr, nullptr);
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(10));
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
    writer_ =
        dds_create_writer(pp_, dds_create_topic(pp_, &hapticd_Command_desc, kCommandTopic, q, nullptr), q, nullptr);
    reader_ = dds_create_reader(
        pp_, dds_create_topic(pp_, &hapticd_CommandStatus_desc, kCommandStatusTopic, q, nullptr), q, nullptr);
    dds_delete_qos(q);
  }
  ~CppClient() { dds_delete(pp_); }
  CppClient(const CppClient&) = delete;
  CppClient& operator=(const CppClient&) = delete;
  bool ok() const { return pp_ > 0 && writer_ > 0 && reader_ > 0; }

  void write(const hapticd_Command& c) {
    dds_return_t rc = DDS_RETCODE_TIMEOUT;
    for (int i = 0; i < 1000 && rc == DDS_RETCODE_TIMEOUT; ++i) rc = dds_write(writer_, &c);  // its history is full
    ASSERT_EQ(rc, DDS_RETCODE_OK);
    ++sends;
  }
  // Takes every status waiting (any client, any command) into on_status.
  template <typename F>
  void take_statuses(F on_status) {
    void* ptrs[64];
    dds_sample_info_t infos[64];
    for (;;) {
      ptrs[0] = nullptr;
      const dds_return_t n = dds_take(reader_, ptrs, infos, 64, 64);
      if (n <= 0) return;
      for (int i = 0; i < n; ++i)
        if (infos[i].valid_data) on_status(*static_cast<const hapticd_CommandStatus*>(ptrs[i]));
      dds_return_loan(reader_, ptrs, n);
    }
  }
  // Takes statuses for (client_id, command_id) until one arrives or `seconds` pass; appends them.
  bool wait_status(const hapticd_Command& c, double seconds, std::vector<hapticd_CommandStatus>& out) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < until) {
      hapticd_CommandStatus st{};
      void* ptr = &st;
      dds_sample_info_t info{};
      if (dds_take(reader_, &ptr, &info, 1, 1) == 1 && info.valid_data && st.command_id == c.command_id &&
          std::strcmp(st.client_id, c.client_id) == 0) {
        out.push_back(st);
        return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }
  int sends = 0;

 private:
  dds_entity_t pp_ = 0, writer_ = 0, reader_ = 0;
};

TEST_F(DdsClientTest, AResentCommandIsAppliedOnceAndAnsweredEachTime) {
  std::thread loop([this] { loop_.run(30.0); });
  CppClient client;
  ASSERT_TRUE(client.ok());
  hapticd_Command c{};
  std::strcpy(c.client_id, "cpp-dedupe");
  c.command_id = 21;
  c.kind = hapticd_SET_OBJECT_POSE;
  char cup[] = "cup";
  c.object_name = cup;  // an unbounded IDL string
  const double pose[7] = {0.1, 0.3, 0.05, 1, 0, 0, 0};
  std::memcpy(c.pose_W, pose, sizeof pose);
  // the protocol: resend until a status comes (the first sends may be dropped while discovery is one-sided)
  std::vector<hapticd_CommandStatus> statuses;
  for (int i = 0; i < 40 && statuses.empty(); ++i) {
    client.write(c);
    client.wait_status(c, 0.5, statuses);
  }
  ASSERT_EQ(statuses.size(), 1u) << "no status after " << client.sends << " sends";
  // now both sides know each other: a resend is answered again, with the first answer, and not re-applied
  for (int i = 0; i < 10 && statuses.size() < 2; ++i) {
    client.write(c);
    client.wait_status(c, 0.5, statuses);
  }
  loop_.stop = true;
  loop.join();
  ASSERT_EQ(statuses.size(), 2u) << "the resend got no status";
  for (const hapticd_CommandStatus& st : statuses) {
    EXPECT_TRUE(st.accepted);
    EXPECT_STREQ(st.reason, "applied");
    EXPECT_EQ(st.applied_at_tick, statuses[0].applied_at_tick);
  }
  EXPECT_EQ(loop_.applied_count, 1);
  const PublisherStats s = publisher_->stats();
  EXPECT_EQ(s.commands_queued, 1u);
  EXPECT_GE(s.commands_duplicate, 1u);
  EXPECT_EQ(s.commands_duplicate + 1, s.commands_received);
  std::printf("dedupe: %d sends, %llu received, %llu duplicates, %zu statuses\n", client.sends,
              static_cast<unsigned long long>(s.commands_received),
              static_cast<unsigned long long>(s.commands_duplicate), statuses.size());
}

// The flood: 10,000 valid commands as fast as one client can write them. Each must get a status:
// applied, or dropped by the documented rate limit; none silently lost.
TEST_F(DdsClientTest, AFloodOfCommandsGetsAStatusForEveryOne) {
  std::thread loop([this] { loop_.run(120.0); });
  CppClient client;
  ASSERT_TRUE(client.ok());
  constexpr uint32_t kFlood = 10000;
  hapticd_Command c{};
  std::strcpy(c.client_id, "cpp-flood");
  c.kind = hapticd_SET_OBJECT_POSE;
  char cup[] = "cup";
  c.object_name = cup;
  const double pose[7] = {0.1, 0.3, 0.05, 1, 0, 0, 0};
  std::memcpy(c.pose_W, pose, sizeof pose);
  std::vector<char> answered(kFlood + 1, 0);
  uint32_t n_answered = 0, n_applied = 0, n_rate_limited = 0, n_other = 0;
  std::string other;
  const auto t0 = std::chrono::steady_clock::now();
  for (uint32_t id = 1; id <= kFlood; ++id) {
    c.command_id = id;
    client.write(c);
  }
  // the protocol: resend what has no status yet every 0.5 s (here the commands sent before discovery
  // completed on the server's side)
  auto resent = std::chrono::steady_clock::now();
  for (int i = 0; i < 4000 && n_answered < kFlood; ++i) {  // 20 s at most
    client.take_statuses([&](const hapticd_CommandStatus& st) {
      if (std::strcmp(st.client_id, c.client_id) != 0 || st.command_id == 0 || st.command_id > kFlood ||
          answered[st.command_id] != 0)
        return;
      answered[st.command_id] = 1;
      ++n_answered;
      if (st.accepted && std::strcmp(st.reason, "applied") == 0) {
        ++n_applied;
      } else if (!st.accepted && std::strncmp(st.reason, "dropped: rate limit", 19) == 0) {
        ++n_rate_limited;
      } else {
        ++n_other;
        other = st.reason;
      }
    });
    if (std::chrono::steady_clock::now() - resent > std::chrono::milliseconds(500)) {
      for (uint32_t id = 1; id <= kFlood; ++id)
        if (answered[id] == 0) {
          c.command_id = id;
          client.write(c);
        }
      resent = std::chrono::steady_clock::now();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  loop_.stop = true;
  loop.join();
  const PublisherStats s = publisher_->stats();
  std::printf(
      "flood: %u commands, %d writes (resends included), %u answered: %u applied, %u dropped by the rate limit "
      "(%g/s, burst 64), %u other; server: %llu received, %llu duplicates, %llu statuses sent, %.2f s\n",
      kFlood, client.sends, n_answered, n_applied, n_rate_limited, kRateHz, n_other,
      static_cast<unsigned long long>(s.commands_received), static_cast<unsigned long long>(s.commands_duplicate),
      static_cast<unsigned long long>(s.statuses_sent), elapsed_s);
  EXPECT_EQ(n_answered, kFlood);
  EXPECT_EQ(n_other, 0u) << other;
  EXPECT_EQ(n_applied + n_rate_limited, kFlood);
  EXPECT_GE(n_applied, 64u);      // the burst at least
  EXPECT_GT(n_rate_limited, 0u);  // the flood exceeds 200/s
  EXPECT_EQ(loop_.applied_count, static_cast<int>(n_applied));
  EXPECT_EQ(s.commands_queued, n_applied);
  EXPECT_EQ(s.commands_rate_limited, n_rate_limited);
}

// Takes one valid sample of type T from a new reader on `topic` (default QoS), loaned, into check().
template <typename T, typename Check>
bool take_one(dds_entity_t pp, const dds_topic_descriptor_t* desc, const char* topic, Check check) {
  const dds_entity_t reader =
      dds_create_reader(pp, dds_create_topic(pp, desc, topic, nullptr, nullptr), nullptr, nullptr);
  for (int i = 0; i < 2000 && reader > 0; ++i) {
    void* ptr = nullptr;
    dds_sample_info_t info{};
    const dds_return_t n = dds_take(reader, &ptr, &info, 1, 1);
    const bool got = n == 1 && info.valid_data;
    if (got) check(*static_cast<const T*>(ptr));
    if (n > 0) dds_return_loan(reader, &ptr, n);
    if (got) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

TEST_F(DdsClientTest, NamesAreCompleteOnEveryTopic) {
  std::thread loop([this] { loop_.run(30.0); });
  const dds_entity_t pp = dds_create_participant(static_cast<dds_domainid_t>(test_domain()), nullptr, nullptr);
  ASSERT_GT(pp, 0);
  std::vector<std::string> hand_names, ros_names, object_names;
  const bool hand = take_one<hapticd_HandState>(pp, &hapticd_HandState_desc, kHandStateTopic, [&](const auto& s) {
    for (uint32_t j = 0; j < s.joint_names._length; ++j) hand_names.emplace_back(s.joint_names._buffer[j]);
  });
  const bool ros = take_one<sensor_msgs_msg_dds__JointState_>(pp, &sensor_msgs_msg_dds__JointState__desc,
                                                              kJointStatesTopic, [&](const auto& s) {
                                                                for (uint32_t j = 0; j < s.name._length; ++j)
                                                                  ros_names.emplace_back(s.name._buffer[j]);
                                                              });
  const bool scene = take_one<hapticd_SceneState>(pp, &hapticd_SceneState_desc, kSceneStateTopic, [&](const auto& s) {
    for (uint32_t o = 0; o < s.objects._length; ++o) object_names.emplace_back(s.objects._buffer[o].name);
  });
  dds_delete(pp);
  loop_.stop = true;
  loop.join();
  ASSERT_TRUE(hand && ros && scene) << hand << ros << scene;
  const std::vector<std::string> expected(std::begin(kJointNames), std::end(kJointNames));
  EXPECT_EQ(hand_names, expected);
  EXPECT_EQ(ros_names, expected);
  EXPECT_EQ(object_names, std::vector<std::string>{kLongObjectName});
}

// One rt/tf transform: the child's pose in its parent's frame.
struct TfEdge {
  std::string parent;
  Vec3 p_PC = Vec3::Zero();
  Quat q_PC = Quat::Identity();
};

// The child's world pose, composed along its chain of parents from `world` (X_WC = X_WP · X_PC).
bool compose_from_world(const std::map<std::string, TfEdge>& tree, const std::string& child, PoseSnapshot& X_WC) {
  std::vector<const TfEdge*> chain;  // child first
  std::string frame = child;
  while (frame != "world") {
    const auto it = tree.find(frame);
    if (it == tree.end() || chain.size() > tree.size()) return false;  // broken, or a cycle
    chain.push_back(&it->second);
    frame = it->second.parent;
  }
  X_WC = PoseSnapshot{};
  for (auto e = chain.rbegin(); e != chain.rend(); ++e) {
    X_WC.p_W += X_WC.q_W * (*e)->p_PC;
    X_WC.q_W = X_WC.q_W * (*e)->q_PC;
  }
  return true;
}

TEST_F(DdsClientTest, TfFormsChainsFromWorldThatComposeToTheJointsWorldPoses) {
  std::thread loop([this] { loop_.run(30.0); });
  const dds_entity_t pp = dds_create_participant(static_cast<dds_domainid_t>(test_domain()), nullptr, nullptr);
  ASSERT_GT(pp, 0);
  std::map<std::string, TfEdge> tree;  // by child frame
  int transforms = 0, children_twice = 0;
  const bool got =
      take_one<tf2_msgs_msg_dds__TFMessage_>(pp, &tf2_msgs_msg_dds__TFMessage__desc, kTfTopic, [&](const auto& m) {
        for (uint32_t i = 0; i < m.transforms._length; ++i) {
          const geometry_msgs_msg_dds__TransformStamped_& t = m.transforms._buffer[i];
          const auto& r = t.transform.rotation;
          const auto& p = t.transform.translation;
          ++transforms;
          children_twice += tree.count(t.child_frame_id) > 0 ? 1 : 0;
          tree[t.child_frame_id] = {t.header.frame_id, Vec3(p.x, p.y, p.z), Quat(r.w, r.x, r.y, r.z)};
        }
      });
  dds_delete(pp);
  loop_.stop = true;
  loop.join();
  ASSERT_TRUE(got);
  EXPECT_EQ(transforms, kOpenXrJointCount);
  EXPECT_EQ(children_twice, 0) << "a child with two parents";
  EXPECT_EQ(tree.count("world"), 0u) << "world is the root";
  // the chains follow the bones; the names are the flat tree's, unchanged
  const auto parent_of = [&](const std::string& child) {
    const auto it = tree.find(child);
    return it == tree.end() ? std::string("(not sent)") : it->second.parent;
  };
  EXPECT_EQ(parent_of("right_palm"), "world");
  EXPECT_EQ(parent_of("right_wrist"), "right_palm");
  EXPECT_EQ(parent_of("right_thumb_metacarpal"), "right_palm");
  EXPECT_EQ(parent_of("right_thumb_tip"), "right_thumb_distal");
  EXPECT_EQ(parent_of("right_index_proximal"), "right_index_metacarpal");
  EXPECT_EQ(parent_of("right_little_tip"), "right_little_distal");
  for (int j = 0; j < kOpenXrJointCount; ++j) {
    const std::string frame = "right_" + std::string(hand::xr_joint_name(j));
    PoseSnapshot X_WJ;
    ASSERT_TRUE(compose_from_world(tree, frame, X_WJ)) << frame << " does not reach world";
    const PoseSnapshot expected = fake_xr_pose_W(j);
    EXPECT_LT((X_WJ.p_W - expected.p_W).norm(), 1e-9) << frame;
    // q and -q are the same rotation
    const double dq = std::min((X_WJ.q_W.coeffs() - expected.q_W.coeffs()).norm(),
                               (X_WJ.q_W.coeffs() + expected.q_W.coeffs()).norm());
    EXPECT_LT(dq, 1e-9) << frame;
  }
}

TEST_F(DdsClientTest, TheRenderedForceAndWhatTheDevicesWereToldAreSeparateFields) {
  std::thread loop([this] { loop_.run(30.0); });
  const dds_entity_t pp = dds_create_participant(static_cast<dds_domainid_t>(test_domain()), nullptr, nullptr);
  ASSERT_GT(pp, 0);
  double rendered_z = 0, device_force = -1, wrench_z = 0;
  bool neutral = false;
  uint32_t faults = 0;
  const bool hand = take_one<hapticd_HandState>(pp, &hapticd_HandState_desc, kHandStateTopic, [&](const auto& s) {
    rendered_z = s.force_W_n[3 * 1 + 2];
    neutral = s.devices_neutral;
    faults = s.safety_faults;
    device_force = s.device_force_n[1];
  });
  const bool ros = take_one<geometry_msgs_msg_dds__WrenchStamped_>(pp, &geometry_msgs_msg_dds__WrenchStamped__desc,
                                                                   "rt/hapticd/index/wrench",
                                                                   [&](const auto& w) { wrench_z = w.wrench.force.z; });
  dds_delete(pp);
  loop_.stop = true;
  loop.join();
  ASSERT_TRUE(hand && ros);
  EXPECT_DOUBLE_EQ(rendered_z, 1.5);  // rendered, although not sent
  EXPECT_DOUBLE_EQ(wrench_z, 1.5);
  EXPECT_TRUE(neutral);
  EXPECT_EQ(faults, 2u);
  EXPECT_DOUBLE_EQ(device_force, 0.0);
}

TEST_F(DdsClientTest, ClientsSeeLivelinessLostWhenTheServerStops) {
  // without --json it prints a line per 0.1 s once samples arrive: stop only after that (under load the
  // client takes seconds to start, and one that never saw the server cannot lose it)
  Child watch(client_command("watch --seconds 60 --until-lost"));
  const dds_entity_t pp = dds_create_participant(static_cast<dds_domainid_t>(test_domain()), nullptr, nullptr);
  const dds_entity_t reader = dds_create_reader(
      pp, dds_create_topic(pp, &hapticd_HandState_desc, kHandStateTopic, nullptr, nullptr), nullptr, nullptr);
  ASSERT_GT(reader, 0);
  std::thread loop([this] { loop_.run(60.0); });
  for (int i = 0; i < 600 && !watch.printed("tick=") && !watch.done(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  loop_.stop = true;
  loop.join();
  publisher_->stop();  // disposes hand_state, then deletes the participant
  // a C++ reader sees the instance disposed (before the writer is gone: NOT_ALIVE_NO_WRITERS)
  bool disposed = false;
  for (int i = 0; i < 1000 && !disposed; ++i) {
    void* ptrs[16] = {nullptr};
    dds_sample_info_t infos[16];
    const dds_return_t n = dds_take(reader, ptrs, infos, 16, 16);
    for (int k = 0; k < n; ++k) disposed = disposed || infos[k].instance_state == DDS_IST_NOT_ALIVE_DISPOSED;
    if (n > 0) dds_return_loan(reader, ptrs, n);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  dds_delete(pp);
  EXPECT_TRUE(disposed) << "hand_state was not disposed on a clean stop";
  watch.join();
  EXPECT_NE(watch.out().find("\"liveliness_lost\": 1"), std::string::npos) << watch.out();
}

// A server killed with SIGKILL (a crash: nothing disposed, nothing unregistered) is noticed by a reader
// of an rt/ topic (no liveliness of its own) when the participant lease expires: 1 s, not Cyclone's 10 s.
TEST(DdsCrash, ReadersOfTheRosTopicsNoticeAKilledServerWithinTheParticipantLease) {
  pin_dds_to_loopback();
  const int domain = test_domain() + 1;
  const pid_t child = fork();  // before this process touches Cyclone: the child is the server
  if (child == 0) {
    PublishConfig c;
    c.enabled = true;
    c.domain_id = domain;
    Publisher server(
        c, ValidationContext{}, [](const ClientCommand&) { return false; }, [](CommandApplied&) { return false; });
    server.start();
    FakeLoop loop;
    loop.publisher = &server;
    loop.run(60.0);
    _exit(0);
  }
  ASSERT_GT(child, 0);
  const dds_entity_t pp = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  const dds_entity_t reader = dds_create_reader(
      pp, dds_create_topic(pp, &sensor_msgs_msg_dds__JointState__desc, kJointStatesTopic, nullptr, nullptr), nullptr,
      nullptr);
  ASSERT_GT(reader, 0);
  bool got = false;
  for (int i = 0; i < 6000 && !got; ++i) {  // 30 s at most for the child to start
    void* ptr = nullptr;
    dds_sample_info_t info{};
    const dds_return_t n = dds_take(reader, &ptr, &info, 1, 1);
    got = n == 1 && info.valid_data;
    if (n > 0) dds_return_loan(reader, &ptr, n);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(child, SIGKILL);
  const auto killed = std::chrono::steady_clock::now();
  waitpid(child, nullptr, 0);
  ASSERT_TRUE(got) << "no joint_states sample from the child server";
  dds_subscription_matched_status_t matched{};
  for (int i = 0; i < 3000; ++i) {  // 15 s at most
    dds_get_subscription_matched_status(reader, &matched);
    if (matched.current_count == 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const double noticed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
  dds_delete(pp);
  std::printf("SIGKILL: rt/hapticd/joint_states reader lost the writer after %.2f s (participant lease 1 s)\n",
              noticed_s);
  EXPECT_EQ(matched.current_count, 0u);
  EXPECT_LT(noticed_s, 8.0) << "not the 1 s participant lease: Cyclone's default is 10 s";
}

}  // namespace
}  // namespace hapticd::publish

namespace hapticd::publish {
namespace {

std::string cyclonedds_cli(const std::string& args) {
  std::string py = HAPTICD_PYTHON;
  const auto slash = py.rfind('/');
  const std::string bin = slash == std::string::npos ? "cyclonedds" : py.substr(0, slash + 1) + "cyclonedds";
  return "env COLUMNS=250 " + bin + " " + args + " -i " + std::to_string(test_domain());
}

TEST_F(DdsClientTest, CycloneCliListsRosTopicsWithExactRosTypeNamesAndShowsOurTypes) {
  std::thread loop([this] { loop_.run(30.0); });
  Child ls(cyclonedds_cli("ls -r 3s --suppress-progress-bar --color none"));
  ls.join();
  Child typeof_hand(cyclonedds_cli("typeof hapticd/hand_state -r 3s --suppress-progress-bar --color none"));
  typeof_hand.join();
  // subscribe runs until interrupted: give it 4 s
  Child subscribe("timeout -s INT 4 " +
                  cyclonedds_cli("subscribe hapticd/hand_state --suppress-progress-bar --color none"));
  subscribe.join();
  loop_.stop = true;
  loop.join();

  for (const char* expected : {"rt/tf", "tf2_msgs::msg::dds_::TFMessage_", "rt/hapticd/joint_states",
                               "sensor_msgs::msg::dds_::JointState_", "rt/hapticd/index/wrench",
                               "geometry_msgs::msg::dds_::WrenchStamped_", "hapticd/hand_state", "hapticd::HandState"})
    EXPECT_NE(ls.out().find(expected), std::string::npos) << expected << " missing from:\n" << ls.out();
  EXPECT_NE(typeof_hand.out().find("struct HandState"), std::string::npos) << typeof_hand.out();
  EXPECT_NE(typeof_hand.out().find("@key string<16>  hand_id"), std::string::npos) << typeof_hand.out();
  EXPECT_NE(subscribe.out().find("HandState("), std::string::npos) << subscribe.out();
  EXPECT_NE(
      subscribe.out().find("joint_names=['index_mcp_flexion', 'index_pip_flexion', 'middle_intermediate_flexion']"),
      std::string::npos)
      << subscribe.out();
}

}  // namespace
}  // namespace hapticd::publish

namespace hapticd::publish {
namespace {

// A two-hand scene's publisher: the right hand and the left one (other_hand_id), both in every snapshot.
class DdsTwoHandsTest : public DdsClientTest {
 protected:
  ValidationContext validation() const override {
    ValidationContext v = DdsClientTest::validation();
    v.other_hand_id = "left";
    return v;
  }
  void SetUp() override {
    DdsClientTest::SetUp();
    loop_.hands = 2;
  }
};

// Up to `wanted` valid samples of type T from a new reader on `topic` (default QoS), each into check().
template <typename T, typename Check>
int take_some(dds_entity_t pp, const dds_topic_descriptor_t* desc, const char* topic, int wanted, Check check) {
  const dds_entity_t reader =
      dds_create_reader(pp, dds_create_topic(pp, desc, topic, nullptr, nullptr), nullptr, nullptr);
  int got = 0;
  for (int i = 0; i < 2000 && reader > 0 && got < wanted; ++i) {
    void* ptr = nullptr;
    dds_sample_info_t info{};
    const dds_return_t n = dds_take(reader, &ptr, &info, 1, 1);
    if (n == 1 && info.valid_data) {
      check(*static_cast<const T*>(ptr));
      ++got;
    }
    if (n > 0) dds_return_loan(reader, &ptr, n);
    if (n <= 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return got;
}

TEST_F(DdsTwoHandsTest, EveryTopicCarriesBothHandsKeyedAndPrefixedBySide) {
  std::thread loop([this] { loop_.run(30.0); });
  const dds_entity_t pp = dds_create_participant(static_cast<dds_domainid_t>(test_domain()), nullptr, nullptr);
  ASSERT_GT(pp, 0);
  // hand_state: one instance per hand (key hand_id), each with its own palm
  std::map<std::string, double> palm_y;
  take_some<hapticd_HandState>(pp, &hapticd_HandState_desc, kHandStateTopic, 20,
                               [&](const auto& s) { palm_y[s.hand_id] = s.palm_pose_W[1]; });
  // rt/tf: both hands in one message, chains from world with the hand's prefix
  std::map<std::string, TfEdge> tree;
  take_some<tf2_msgs_msg_dds__TFMessage_>(pp, &tf2_msgs_msg_dds__TFMessage__desc, kTfTopic, 1, [&](const auto& m) {
    for (uint32_t i = 0; i < m.transforms._length; ++i) {
      const geometry_msgs_msg_dds__TransformStamped_& t = m.transforms._buffer[i];
      const auto& r = t.transform.rotation;
      const auto& p = t.transform.translation;
      tree[t.child_frame_id] = {t.header.frame_id, Vec3(p.x, p.y, p.z), Quat(r.w, r.x, r.y, r.z)};
    }
  });
  // joint_states: both hands in one message, every name prefixed by its hand
  std::vector<std::string> ros_names;
  std::vector<double> ros_positions;
  take_some<sensor_msgs_msg_dds__JointState_>(pp, &sensor_msgs_msg_dds__JointState__desc, kJointStatesTopic, 1,
                                              [&](const auto& s) {
                                                for (uint32_t j = 0; j < s.name._length; ++j) {
                                                  ros_names.emplace_back(s.name._buffer[j]);
                                                  ros_positions.push_back(s.position._buffer[j]);
                                                }
                                              });
  // wrench: per hand and finger
  double left_z = 0, right_z = 0;
  const int left = take_some<geometry_msgs_msg_dds__WrenchStamped_>(pp, &geometry_msgs_msg_dds__WrenchStamped__desc,
                                                                    "rt/hapticd/left/index/wrench", 1,
                                                                    [&](const auto& w) { left_z = w.wrench.force.z; });
  const int right = take_some<geometry_msgs_msg_dds__WrenchStamped_>(
      pp, &geometry_msgs_msg_dds__WrenchStamped__desc, "rt/hapticd/right/index/wrench", 1,
      [&](const auto& w) { right_z = w.wrench.force.z; });
  dds_delete(pp);
  loop_.stop = true;
  loop.join();

  ASSERT_EQ(palm_y.size(), 2u);
  EXPECT_DOUBLE_EQ(palm_y["right"], 0.2);
  EXPECT_DOUBLE_EQ(palm_y["left"], 1.2);
  for (const char* side : {"right", "left"}) {
    const std::string prefix = std::string(side) + "_";
    ASSERT_EQ(tree.count(prefix + "palm"), 1u) << side;
    EXPECT_EQ(tree[prefix + "palm"].parent, "world");
    EXPECT_EQ(tree[prefix + "index_tip"].parent, prefix + "index_distal");
    for (int j = 0; j < kOpenXrJointCount; ++j) {
      const std::string frame = prefix + std::string(hand::xr_joint_name(j));
      PoseSnapshot X_WJ;
      ASSERT_TRUE(compose_from_world(tree, frame, X_WJ)) << frame << " does not reach world";
      const PoseSnapshot expected = side[0] == 'l' ? left_xr_pose_W(j) : fake_xr_pose_W(j);
      EXPECT_LT((X_WJ.p_W - expected.p_W).norm(), 1e-9) << frame;
    }
  }
  EXPECT_EQ(tree.size(), 2u * kOpenXrJointCount);
  std::vector<std::string> expected_names;
  for (const char* side : {"right", "left"})
    for (int j = 0; j < 3; ++j) expected_names.push_back(std::string(side) + "_" + std::string(hand::joint_name(j)));
  EXPECT_EQ(ros_names, expected_names);
  ASSERT_EQ(ros_positions.size(), 6u);
  EXPECT_DOUBLE_EQ(ros_positions[0], 0.25);
  EXPECT_DOUBLE_EQ(ros_positions[3], -0.5);  // the left hand's first joint
  ASSERT_EQ(left + right, 2);
  EXPECT_DOUBLE_EQ(right_z, 1.5);
  EXPECT_DOUBLE_EQ(left_z, 0.7);
}

}  // namespace
}  // namespace hapticd::publish
