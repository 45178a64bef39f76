#include "engine/record/ros2_messages.h"

#include <bit>
#include <cstring>

namespace hapticd::record::ros2 {

static_assert(std::endian::native == std::endian::little, "the CDR written here is little-endian");

namespace {

// XCDR1 little-endian: alignment counts from the end of the encapsulation header.
class Cdr {
 public:
  explicit Cdr(std::vector<uint8_t>& out) : out_(out) {
    out_.clear();
    static constexpr uint8_t kEncapsulation[4] = {0x00, 0x01, 0x00, 0x00};  // CDR_LE, options 0
    append(kEncapsulation, sizeof kEncapsulation);
  }
  template <typename T>
  void put(T v) {
    align(sizeof(T));
    append(&v, sizeof(T));
  }
  void string(std::string_view s) {  // uint32 length counting the terminating NUL, the bytes, the NUL
    put<uint32_t>(static_cast<uint32_t>(s.size() + 1));
    append(s.data(), s.size());
    out_.push_back(0);
  }
  void header(const Stamp& stamp, std::string_view frame_id) {  // std_msgs/Header
    put<int32_t>(stamp.sec);
    put<uint32_t>(stamp.nanosec);
    string(frame_id);
  }
  void vector3(const Vec3& v) {
    put<double>(v.x());
    put<double>(v.y());
    put<double>(v.z());
  }

 private:
  // resize + memcpy: GCC 12 at -O3 misreads vector::insert of a byte range as an overflow (-Werror)
  void append(const void* p, size_t n) {
    if (n == 0) return;
    const size_t at = out_.size();
    out_.resize(at + n);
    std::memcpy(out_.data() + at, p, n);
  }
  void align(size_t n) {
    while ((out_.size() - 4) % n != 0) out_.push_back(0);
  }
  std::vector<uint8_t>& out_;
};

constexpr std::string_view kSeparator =
    "================================================================================\n";

std::string with_dependencies(std::string_view own, std::initializer_list<std::string_view> deps) {
  std::string s(own);
  for (std::string_view d : deps) {
    s += kSeparator;
    s += d;
  }
  return s;
}

constexpr std::string_view kHeaderMsg = "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n";
constexpr std::string_view kTimeMsg = "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n";
constexpr std::string_view kVector3Msg = "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n";
constexpr std::string_view kQuaternionMsg =
    "MSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w\n";
constexpr std::string_view kTransformStampedMsg =
    "MSG: geometry_msgs/TransformStamped\nstd_msgs/Header header\nstring child_frame_id\n"
    "geometry_msgs/Transform transform\n";
constexpr std::string_view kTransformMsg =
    "MSG: geometry_msgs/Transform\ngeometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n";
constexpr std::string_view kWrenchMsg =
    "MSG: geometry_msgs/Wrench\ngeometry_msgs/Vector3 force\ngeometry_msgs/Vector3 torque\n";

}  // namespace

Stamp stamp_from_ns(uint64_t ns) {
  return {static_cast<int32_t>(ns / 1000000000ull), static_cast<uint32_t>(ns % 1000000000ull)};
}

void encode_tf_message(const Stamp& stamp, const std::vector<Transform>& transforms, std::vector<uint8_t>& out) {
  Cdr c(out);
  c.put<uint32_t>(static_cast<uint32_t>(transforms.size()));
  for (const Transform& t : transforms) {
    c.header(stamp, t.frame_id);
    c.string(t.child_frame_id);
    c.vector3(t.translation);
    c.put<double>(t.rotation.x());  // ROS order: x y z w
    c.put<double>(t.rotation.y());
    c.put<double>(t.rotation.z());
    c.put<double>(t.rotation.w());
  }
}

void encode_joint_state(const Stamp& stamp, std::string_view frame_id, const std::vector<std::string>& names,
                        const std::vector<double>& position, std::vector<uint8_t>& out) {
  Cdr c(out);
  c.header(stamp, frame_id);
  c.put<uint32_t>(static_cast<uint32_t>(names.size()));
  for (const std::string& n : names) c.string(n);
  c.put<uint32_t>(static_cast<uint32_t>(position.size()));
  for (double p : position) c.put<double>(p);
  c.put<uint32_t>(0);  // velocity: none
  c.put<uint32_t>(0);  // effort: none
}

void encode_wrench_stamped(const Stamp& stamp, std::string_view frame_id, const Vec3& force, const Vec3& torque,
                           std::vector<uint8_t>& out) {
  Cdr c(out);
  c.header(stamp, frame_id);
  c.vector3(force);
  c.vector3(torque);
}

std::string tf_message_definition() {
  return with_dependencies("geometry_msgs/TransformStamped[] transforms\n",
                           {kTransformStampedMsg, kHeaderMsg, kTimeMsg, kTransformMsg, kVector3Msg, kQuaternionMsg});
}

std::string joint_state_definition() {
  return with_dependencies(
      "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort\n",
      {kHeaderMsg, kTimeMsg});
}

std::string wrench_stamped_definition() {
  return with_dependencies("std_msgs/Header header\ngeometry_msgs/Wrench wrench\n",
                           {kHeaderMsg, kTimeMsg, kWrenchMsg, kVector3Msg});
}

}  // namespace hapticd::record::ros2
