"""Bags written message by message with the rosbags library alone (its Writer and its CDR / ROS 1
serialisers), independent of pysim's bag writer: the inputs of the bag tests."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from rosbags.typesys import Stores, get_typestore

STORE = get_typestore(Stores.ROS2_HUMBLE)
T = STORE.types
NS = 1_000_000_000


def header(ns: int, frame: str = "base_link"):
    return T["std_msgs/msg/Header"](stamp=T["builtin_interfaces/msg/Time"](sec=int(ns // NS), nanosec=int(ns % NS)),
                                    frame_id=frame)


def joint_state(ns, names, position=(), velocity=(), frame="base_link"):
    return T["sensor_msgs/msg/JointState"](header=header(ns, frame), name=list(names),
                                           position=np.array(position, float), velocity=np.array(velocity, float),
                                           effort=np.zeros(0))


def _quat(yaw):
    return T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=float(np.sin(yaw / 2)), w=float(np.cos(yaw / 2)))


def _v3(x=0.0, y=0.0, z=0.0):
    return T["geometry_msgs/msg/Vector3"](x=float(x), y=float(y), z=float(z))


def imu(ns, wz, frame="imu_link"):
    return T["sensor_msgs/msg/Imu"](header=header(ns, frame), orientation=_quat(0.0), orientation_covariance=np.zeros(9),
                                    angular_velocity=_v3(0, 0, wz), angular_velocity_covariance=np.zeros(9),
                                    linear_acceleration=_v3(), linear_acceleration_covariance=np.zeros(9))


def pose_stamped(ns, x, y, yaw, frame="map"):
    return T["geometry_msgs/msg/PoseStamped"](header=header(ns, frame), pose=T["geometry_msgs/msg/Pose"](
        position=T["geometry_msgs/msg/Point"](x=float(x), y=float(y), z=0.0), orientation=_quat(yaw)))


def odometry(ns, x, y, yaw, frame="map", child="base_link"):
    P = T["geometry_msgs/msg/Point"]
    return T["nav_msgs/msg/Odometry"](
        header=header(ns, frame), child_frame_id=child,
        pose=T["geometry_msgs/msg/PoseWithCovariance"](pose=T["geometry_msgs/msg/Pose"](
            position=P(x=float(x), y=float(y), z=0.0), orientation=_quat(yaw)), covariance=np.zeros(36)),
        twist=T["geometry_msgs/msg/TwistWithCovariance"](twist=T["geometry_msgs/msg/Twist"](linear=_v3(), angular=_v3()),
                                                         covariance=np.zeros(36)))


def tf(ns, transforms):
    """transforms: [(parent, child, x, y, yaw)]."""
    return T["tf2_msgs/msg/TFMessage"](transforms=[T["geometry_msgs/msg/TransformStamped"](
        header=header(ns, p), child_frame_id=c,
        transform=T["geometry_msgs/msg/Transform"](translation=_v3(x, y, 0.0), rotation=_quat(yaw)))
        for p, c, x, y, yaw in transforms])


def write_ros2(path: Path, messages, storage: str = "sqlite3") -> Path:
    """messages: iterable of (topic, record time ns, message object)."""
    from rosbags.rosbag2 import StoragePlugin, Writer
    conns = {}
    with Writer(path, version=9, storage_plugin=StoragePlugin[storage.upper()]) as w:
        for topic, rec, msg in messages:
            if topic not in conns:
                conns[topic] = w.add_connection(topic, msg.__msgtype__, typestore=STORE)
            w.write(conns[topic], int(rec), STORE.serialize_cdr(msg, msg.__msgtype__))
    return path


def write_ros1(path: Path, messages) -> Path:
    from rosbags.rosbag1 import Writer
    store1 = get_typestore(Stores.ROS1_NOETIC)
    conns = {}
    with Writer(path) as w:
        for topic, rec, msg in messages:
            mt = msg.__msgtype__
            if topic not in conns:
                conns[topic] = w.add_connection(topic, mt, typestore=store1)
            m1 = store1.types[mt]
            w.write(conns[topic], int(rec), store1.serialize_ros1(_to_ros1(msg, store1), mt))
    return path


def _to_ros1(msg, store1):
    """The same message in the ROS 1 type store (its Header has a seq)."""
    import dataclasses
    mt = msg.__msgtype__
    cls = store1.types[mt]
    vals = {}
    for f in dataclasses.fields(cls):
        v = getattr(msg, f.name, None)
        if f.name == "seq":
            v = 256                 # its bytes 00 01 00 00 begin the message like a CDR header would
        elif f.name == "stamp" and hasattr(v, "nanosec"):
            v = store1.types["builtin_interfaces/msg/Time"](sec=v.sec, nanosec=v.nanosec)
        elif dataclasses.is_dataclass(v):
            v = _to_ros1(v, store1)
        elif isinstance(v, list) and v and dataclasses.is_dataclass(v[0]):
            v = [_to_ros1(x, store1) for x in v]
        vals[f.name] = v
    return cls(**vals)


def drive(n: int, dt: float, v: float, beta: float, r: float, l12: float, l3: float):
    """No-slip drive of the tricycle at forward speed v (m/s) with the rear steering at beta (rad,
    counter-clockwise): the ROS joint velocities (a positive one rolls forward), the yaw rate and the
    closed-form ROS pose (x forward, y left) of every sample."""
    w = -np.tan(beta) * v / l3                     # rear-wheel steering: beta > 0 turns clockwise
    vr, vl = (v + l12 * w) / r, (v - l12 * w) / r
    t = np.arange(n) * dt
    yaw = w * t
    if abs(w) > 0:
        x, y = v / w * np.sin(yaw), v / w * (1 - np.cos(yaw))
    else:
        x, y = v * t, 0 * t
    return t, vr, vl, w, np.column_stack([x, y, yaw])
