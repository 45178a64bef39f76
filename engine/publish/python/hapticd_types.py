"""Python mirrors of hapticd's DDS types (engine/publish/idl/hapticd/HandState.idl and the ROS 2 types).

Names, field names and order must match the IDL exactly: Cyclone matches types by their XTypes
description, so a renamed field means no samples. Use these as the pattern for other clients.
"""
from dataclasses import dataclass, field

from cyclonedds.idl import IdlEnum, IdlStruct
from cyclonedds.idl.annotations import final, key
import cyclonedds.idl.types as t


@final
@dataclass
class Vec3(IdlStruct, typename="hapticd::Vec3"):
    x: t.float64 = 0.0
    y: t.float64 = 0.0
    z: t.float64 = 0.0


@final
@dataclass
class Quat(IdlStruct, typename="hapticd::Quat"):
    w: t.float64 = 1.0
    x: t.float64 = 0.0
    y: t.float64 = 0.0
    z: t.float64 = 0.0


@final
@dataclass
class Pose(IdlStruct, typename="hapticd::Pose"):
    position: Vec3 = field(default_factory=Vec3)
    orientation: Quat = field(default_factory=Quat)


@final
@dataclass
class JointLocation(IdlStruct, typename="hapticd::JointLocation"):
    pose_W: Pose = field(default_factory=Pose)
    radius_m: t.float64 = 0.0


@final
@dataclass
class Fingertip(IdlStruct, typename="hapticd::Fingertip"):
    p_W_tracked: Vec3 = field(default_factory=Vec3)
    p_W_proxy: Vec3 = field(default_factory=Vec3)
    in_contact: bool = False
    depth_m: t.float64 = 0.0
    f_W_n: Vec3 = field(default_factory=Vec3)
    f_F_n: Vec3 = field(default_factory=Vec3)


@final
@dataclass
class SensorHealth(IdlStruct, typename="hapticd::SensorHealth"):
    sensor_id: t.byte = 0
    raw_status: t.byte = 0
    mag_disturbed: bool = False
    at_rest: bool = False
    gyro_bias_rad_s: Vec3 = field(default_factory=Vec3)


@final
@dataclass
class LoopTiming(IdlStruct, typename="hapticd::LoopTiming"):
    tick_mean_us: t.float64 = 0.0
    tick_p99_us: t.float64 = 0.0
    tick_max_us: t.float64 = 0.0
    deadline_misses: t.uint64 = 0


@final
@dataclass
class HandState(IdlStruct, typename="hapticd::HandState"):
    hand_id: t.bounded_str[16]
    tick: t.uint64
    time_s: t.float64
    stamp_ns: t.int64
    hand_valid: bool
    palm_pose_W: Pose
    joint_names: t.sequence[t.bounded_str[24], 32]
    joint_angles_rad: t.sequence[t.float64, 32]
    openxr_joints: t.array[JointLocation, 26]
    contact_valid: bool
    fingertips: t.array[Fingertip, 5]
    device_valid: bool
    servo_pulse_us: t.array[t.uint16, 15]
    sensors: t.sequence[SensorHealth, 16]
    timing: LoopTiming
    key("hand_id")


@final
@dataclass
class ObjectPose(IdlStruct, typename="hapticd::ObjectPose"):
    name: t.bounded_str[64]
    pose_W: Pose
    linear_velocity_W: Vec3
    key("name")


@final
@dataclass
class SceneState(IdlStruct, typename="hapticd::SceneState"):
    tick: t.uint64
    time_s: t.float64
    objects: t.sequence[ObjectPose, 64]


class CommandKind(IdlEnum, typename="hapticd::CommandKind"):
    SET_WRIST_POSE = 0
    SET_OBJECT_POSE = 1
    CALIBRATION_STEP = 2
    RESET = 3
    RELOAD_SCENE = 4


@final
@dataclass
class Command(IdlStruct, typename="hapticd::Command"):
    client_id: t.bounded_str[64]
    command_id: t.uint32
    kind: CommandKind
    hand_id: t.bounded_str[16] = ""
    object_name: t.bounded_str[64] = ""
    pose_W: Pose = field(default_factory=Pose)
    calibration_step: t.bounded_str[32] = ""
    key("client_id")


@final
@dataclass
class CommandStatus(IdlStruct, typename="hapticd::CommandStatus"):
    client_id: t.bounded_str[64]
    command_id: t.uint32
    accepted: bool
    reason: t.bounded_str[256]
    applied_at_tick: t.uint64
    key("client_id")


# ROS 2 types, as rmw_cyclonedds names them on the wire.
@final
@dataclass
class Time_(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
    sec: t.int32 = 0
    nanosec: t.uint32 = 0


@final
@dataclass
class Header_(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
    stamp: Time_ = field(default_factory=Time_)
    frame_id: str = ""


@final
@dataclass
class JointState_(IdlStruct, typename="sensor_msgs::msg::dds_::JointState_"):
    header: Header_
    name: t.sequence[str]
    position: t.sequence[t.float64]
    velocity: t.sequence[t.float64]
    effort: t.sequence[t.float64]


@final
@dataclass
class Vector3_(IdlStruct, typename="geometry_msgs::msg::dds_::Vector3_"):
    x: t.float64 = 0.0
    y: t.float64 = 0.0
    z: t.float64 = 0.0


@final
@dataclass
class Wrench_(IdlStruct, typename="geometry_msgs::msg::dds_::Wrench_"):
    force: Vector3_ = field(default_factory=Vector3_)
    torque: Vector3_ = field(default_factory=Vector3_)


@final
@dataclass
class WrenchStamped_(IdlStruct, typename="geometry_msgs::msg::dds_::WrenchStamped_"):
    header: Header_
    wrench: Wrench_


TOPIC_HAND_STATE = "hapticd/hand_state"
TOPIC_SCENE_STATE = "hapticd/scene_state"
TOPIC_COMMAND = "hapticd/command"
TOPIC_COMMAND_STATUS = "hapticd/command_status"
TOPIC_JOINT_STATES = "rt/hapticd/joint_states"
FINGERS = ("thumb", "index", "middle", "ring", "little")
