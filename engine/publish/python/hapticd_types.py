"""Python mirrors of hapticd's DDS types (engine/publish/idl/hapticd/HandState.idl and the ROS 2 types).

Names, field names and order must match the IDL exactly: Cyclone matches types by their XTypes
description, so a renamed field means no samples. Use these as the pattern for other clients.
"""
from dataclasses import dataclass, field

from cyclonedds.idl import IdlEnum, IdlStruct
from cyclonedds.idl.annotations import final, key
import cyclonedds.idl.types as t


POSE_IDENTITY = (0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)  # [x y z qw qx qy qz]


@final
@dataclass
class HandState(IdlStruct, typename="hapticd::HandState"):
    hand_id: t.bounded_str[16]
    tick: t.uint64
    time_s: t.float64
    stamp_ns: t.int64
    hand_valid: bool
    palm_pose_W: t.array[t.float64, 7]
    joint_names: t.sequence[str, 32]
    joint_angles_rad: t.sequence[t.float64, 32]
    openxr_pose_W: t.array[t.float64, 182]
    openxr_radius_m: t.array[t.float64, 26]
    contact_valid: bool
    in_contact: t.array[bool, 5]
    tip_tracked_W: t.array[t.float64, 15]
    tip_proxy_W: t.array[t.float64, 15]
    depth_m: t.array[t.float64, 5]
    force_W_n: t.array[t.float64, 15]
    force_F_n: t.array[t.float64, 15]
    device_valid: bool
    servo_pulse_us: t.array[t.uint16, 15]
    sensor_status: t.sequence[t.byte, 16]
    mag_disturbed: t.sequence[bool, 16]
    at_rest: t.sequence[bool, 16]
    gyro_bias_rad_s: t.sequence[t.float64, 48]
    tick_mean_us: t.float64
    tick_p99_us: t.float64
    tick_max_us: t.float64
    deadline_misses: t.uint64
    glove_connected: bool
    glove_frames_received: t.uint64
    glove_frames_dropped: t.uint64
    glove_frames_corrupt: t.uint64
    glove_bytes_discarded: t.uint64
    glove_frames_overrun: t.uint64
    glove_reconnects: t.uint64
    device_connected: bool
    device_commands_dropped: t.uint64
    device_write_errors: t.uint64
    device_reconnects: t.uint64
    device_ack_timeouts: t.uint64
    device_rx_corrupt: t.uint64
    device_board_watchdog_trips: t.uint64
    devices_neutral: bool
    devices_latched: bool
    safety_faults: t.uint32
    device_force_n: t.array[t.float64, 5]
    key("hand_id")


@final
@dataclass
class ObjectPose(IdlStruct, typename="hapticd::ObjectPose"):
    name: str
    pose_W: t.array[t.float64, 7]
    v_W: t.array[t.float64, 3]
    material: str = ""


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
    SET_MATERIAL = 5
    SPAWN_ENTITY = 6
    REMOVE_ENTITY = 7


@final
@dataclass
class Command(IdlStruct, typename="hapticd::Command"):
    client_id: t.bounded_str[64]
    command_id: t.uint32
    kind: CommandKind
    hand_id: t.bounded_str[16] = ""
    object_name: str = ""
    pose_W: t.array[t.float64, 7] = POSE_IDENTITY
    calibration_step: t.bounded_str[32] = ""
    material: t.bounded_str[32] = ""
    shape: t.bounded_str[16] = ""
    size_m: t.array[t.float64, 3] = (0.0, 0.0, 0.0)
    kinematic: bool = False
    mesh_file: t.bounded_str[256] = ""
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


class ContactEventKind(IdlEnum, typename="hapticd::ContactEventKind"):
    CONTACT_BEGAN = 0
    CONTACT_ENDED = 1
    GRASP_BEGAN = 2
    GRASP_ENDED = 3


@final
@dataclass
class ContactEvent(IdlStruct, typename="hapticd::ContactEvent"):
    hand_id: t.bounded_str[16]
    tick: t.uint64
    time_s: t.float64
    stamp_ns: t.int64
    kind: ContactEventKind
    finger: t.bounded_str[8]
    other_finger: t.bounded_str[8]
    entity: t.bounded_str[64]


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
TOPIC_EVENTS = "hapticd/events"
TOPIC_JOINT_STATES = "rt/hapticd/joint_states"
FINGERS = ("thumb", "index", "middle", "ring", "little")
