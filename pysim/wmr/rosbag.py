"""ROS bags in and out for the forklift's slip odometry, without a ROS installation (the pure-Python
``rosbags`` library): ROS 2 bags in the sqlite3 and MCAP storage formats and ROS 1 bags are read,
ROS 2 bags are written.

Read: ``sensor_msgs/msg/JointState`` gives the drive-wheel rates (``velocity``, rad/s; the finite
difference of ``position`` over the period when a message carries no velocity) and the steering
angle (``position``, rad); ``sensor_msgs/msg/Imu`` optionally the yaw rate (``angular_velocity.z``,
rad/s); ``nav_msgs/msg/Odometry``, ``geometry_msgs/msg/PoseStamped`` or ``tf2_msgs/msg/TFMessage``
(the transform whose child frame is the base frame) optionally the ground truth.  Which joint is
which wheel, the topics and the frames are a ``RosConfig`` (the ``[ros]`` table of a robot file).

Conventions, converted here once and nowhere else:

* ROS (REP 103): base_link x forward, y left, z up, yaw counter-clockwise; a wheel joint's positive
  velocity rolls the robot forward (``wheel_sign = 1``, the usual diff-drive convention).
* This project (``pysim.wmr``): frame R with x_R to the right (towards wheel 1), y_R forward; a
  forward-rolling wheel turns with a *negative* rate; beta3 counter-clockwise from x_R to the axle.
* So: phi_dot = -wheel_sign * joint velocity; beta3 = steering_sign * joint position + offset;
  body velocity (v_x, v_y, omega) in R <-> twist (linear.x, linear.y, angular.z) =
  (v_y, -v_x, omega) in base_link; a pose (X, Y, theta) (theta the angle of x_R) <-> the ROS pose
  (x, y, yaw) = (Y, -X, theta): the ROS frame is the project's world turned by -90 deg, so a robot
  at theta = 0 heads along ROS +x.

Time: message header stamps by default (``record_time=True``: the bag's record time); every stream
is sorted by its time, and out-of-order messages, repeated stamps and gaps (a period above
``GAP_FACTOR`` times the median) are counted in the read's ``info``, never bridged silently (the
estimators hold a sample's velocity over its period, so a gap is integrated with the velocity at its
end).  Streams of other messages (a steering joint in messages of its own, the IMU, the truth) are
interpolated linearly onto the stamps of the right-wheel joint (the encoder stream).

Speed and memory: messages are read in chunks of ``CHUNK``; in a chunk, the messages of one topic
with the same byte layout as the first one (the same joint names and frame ids: the usual case) are
decoded at once with numpy from their CDR bytes, the others one by one by the library's
deserialiser (so are ROS 1 bags).  Only the numbers needed are kept (about 100 bytes a sample).
"""

from __future__ import annotations

import gc
import math
import os
import shutil
import struct
import tempfile
from itertools import islice
from dataclasses import dataclass, field, fields
from pathlib import Path

import numpy as np

from ..core.errors import InputError
from . import logs

__all__ = ["JOINT_STATE", "IMU", "ODOMETRY", "POSE_STAMPED", "TF_MESSAGE", "TRUTH_TYPES", "CHUNK", "GAP_FACTOR",
           "STORAGES", "RosConfig", "config_from_table", "BagRead", "read_bag", "check_output_bag",
           "write_sensor_bag", "write_odometry_bag", "body_to_ros", "ros_to_body", "pose_to_ros",
           "ros_to_pose", "yaw_to_quaternion", "quaternion_to_yaw", "typestore", "load_config", "decode"]

JOINT_STATE = "sensor_msgs/msg/JointState"
IMU = "sensor_msgs/msg/Imu"
ODOMETRY = "nav_msgs/msg/Odometry"
POSE_STAMPED = "geometry_msgs/msg/PoseStamped"
TF_MESSAGE = "tf2_msgs/msg/TFMessage"
TRUTH_TYPES = (ODOMETRY, POSE_STAMPED, TF_MESSAGE)
CHUNK = 16384                # messages read before a chunk is decoded
GAP_FACTOR = 1.5             # a period above 1.5 x the median period is a gap (one lost message is one)
STORAGES = ("mcap", "sqlite3")
NS = 1_000_000_000


# ----------------------------------------------------------------------------------------------
# Configuration: the [ros] table of a robot file, or the command line
# ----------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class RosConfig:
    right_wheel: str = "right_wheel_joint"     # joint of wheel 1 (at +l12, x_R side)
    left_wheel: str = "left_wheel_joint"       # joint of wheel 2
    steering: str = "steering_joint"           # joint whose position is the steering angle
    wheel_sign: float = 1.0                    # +1: a positive joint velocity rolls forward (REP 103 axes)
    steering_sign: float = 1.0                 # +1: a positive joint position turns counter-clockwise
    steering_offset_deg: float = 0.0           # deg added to the steering angle
    joint_topic: str = "/joint_states"
    imu_topic: str = "/imu/data"               # optional: used when the bag has it
    truth_topic: str = "/ground_truth"         # optional: Odometry, PoseStamped or TFMessage
    odom_topic: str = "/odom"                  # written odometry
    tf_topic: str = "/tf"                      # written transforms
    odom_frame: str = "odom"
    base_frame: str = "base_link"
    truth_frame: str = ""                      # TFMessage truth: the parent frame ("" any)
    required: tuple = ()                       # optional topics the user named: missing is an error

    def __post_init__(self):
        for k in ("wheel_sign", "steering_sign"):
            if getattr(self, k) not in (1.0, -1.0):
                raise InputError(f"ros.{k} must be 1 or -1, got {getattr(self, k)!r}")
        if not math.isfinite(self.steering_offset_deg) or abs(self.steering_offset_deg) > 360:
            raise InputError(f"ros.steering_offset_deg must be within +-360 deg, got {self.steering_offset_deg!r}")
        for k in ("right_wheel", "left_wheel", "steering", "joint_topic", "odom_topic", "tf_topic", "odom_frame",
                  "base_frame"):
            if not isinstance(getattr(self, k), str) or not getattr(self, k).strip():
                raise InputError(f"ros.{k} must be a non-empty name, got {getattr(self, k)!r}")
        if len({self.right_wheel, self.left_wheel, self.steering}) != 3:
            raise InputError("ros: the right wheel, left wheel and steering joints must be three different joints")


_KEYS = {f.name for f in fields(RosConfig)} - {"required"}


def config_from_table(table: dict | None, source: str = "[ros]", **overrides) -> RosConfig:
    """A RosConfig from a robot file's ``[ros]`` table, then the given overrides (None: keep)."""
    vals = {}
    for key, val in (table or {}).items():
        if key not in _KEYS:
            raise InputError(f"{source}: ros.{key}: unknown field (known: {', '.join(sorted(_KEYS))})")
        ref = getattr(RosConfig, key)
        if isinstance(ref, float):
            if isinstance(val, bool) or not isinstance(val, (int, float)):
                raise InputError(f"{source}: ros.{key}: expected a number, got {val!r}")
            val = float(val)
        elif not isinstance(val, str):
            raise InputError(f"{source}: ros.{key}: expected a string, got {val!r}")
        vals[key] = val
    vals.update({k: v for k, v in overrides.items() if v is not None})
    return RosConfig(**vals)


# ----------------------------------------------------------------------------------------------
# Frame conventions (the one place they are converted)
# ----------------------------------------------------------------------------------------------
def body_to_ros(vel: np.ndarray) -> np.ndarray:
    """Body velocities (3, n) (v_x right, v_y forward, omega) of frame R -> base_link twist
    (linear.x forward, linear.y left, angular.z), m/s and rad/s."""
    return np.stack([vel[1], -vel[0], vel[2]])


def ros_to_body(tw: np.ndarray) -> np.ndarray:
    """The inverse of ``body_to_ros``."""
    return np.stack([-tw[1], tw[0], tw[2]])


# the same map as a matrix, for covariances: twist = T @ (v_x, v_y, omega)
_T_BODY = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])


def pose_to_ros(poses: np.ndarray) -> np.ndarray:
    """Poses (n, 3) (X, Y, theta of x_R) in the project's world -> (x, y, yaw) in the ROS frame."""
    return np.column_stack([poses[:, 1], -poses[:, 0], poses[:, 2]])


def ros_to_pose(p: np.ndarray) -> np.ndarray:
    """The inverse of ``pose_to_ros`` (yaw unwrapped into a continuous theta)."""
    return np.column_stack([-p[:, 1], p[:, 0], np.unwrap(p[:, 2])])


def yaw_to_quaternion(yaw: np.ndarray) -> np.ndarray:
    """(n, 4) quaternions x, y, z, w of rotations by yaw about z."""
    yaw = np.asarray(yaw, float)
    z = np.zeros_like(yaw)
    return np.column_stack([z, z, np.sin(yaw / 2), np.cos(yaw / 2)])


def quaternion_to_yaw(q: np.ndarray) -> np.ndarray:
    """Yaw (rad, in (-pi, pi]) of (n, 4) quaternions x, y, z, w."""
    x, y, z, w = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    return np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


# ----------------------------------------------------------------------------------------------
# CDR byte layouts (little-endian CDR, the ROS 2 serialisation)
# ----------------------------------------------------------------------------------------------
class _Cursor:
    """Walks a CDR message: offsets of the fields, alignment relative to the 4-byte header."""

    def __init__(self, raw):
        self.b, self.o = raw, 4
        self.variable = []                 # byte ranges that may differ between same-layout messages

    def align(self, n):
        self.o += (-(self.o - 4)) % n

    def u32(self) -> int:
        self.align(4)
        v = struct.unpack_from("<I", self.b, self.o)[0]
        self.o += 4
        return v

    def string(self) -> str:
        n = self.u32()
        s = bytes(self.b[self.o:self.o + max(n - 1, 0)]).decode("utf-8", "replace")
        self.o += n
        return s

    def stamp(self) -> int:
        self.align(4)
        o = self.o
        self.o += 8
        self.variable.append((o, o + 8))
        return o

    def doubles(self, n: int) -> tuple[int, int]:
        if n:
            self.align(8)
        o = self.o
        self.o += 8 * n
        self.variable.append((o, o + 8 * n))
        return o, n

    def dseq(self) -> tuple[int, int]:
        return self.doubles(self.u32())


def _records(msgtype: str, c: _Cursor) -> list[tuple[tuple, int, dict]]:
    """The records of one message: (key of strings, stamp offset, {field: (offset, count)})."""
    if msgtype == TF_MESSAGE:
        out = []
        for _ in range(c.u32()):
            st = c.stamp()
            frame, child = c.string(), c.string()
            out.append(((frame, child), st, {"position": c.doubles(3), "orientation": c.doubles(4)}))
        return out
    st = c.stamp()
    frame = c.string()
    if msgtype == JOINT_STATE:
        names = tuple(c.string() for _ in range(c.u32()))
        pos, vel = c.dseq(), c.dseq()
        c.dseq()
        return [(names, st, {"position": pos, "velocity": vel})]
    if msgtype == IMU:
        c.doubles(4 + 9)
        ang = c.doubles(3)
        c.doubles(9 + 3 + 9)
        return [((frame,), st, {"angular_velocity": ang})]
    if msgtype == ODOMETRY:
        child = c.string()
        pos, ori = c.doubles(3), c.doubles(4)
        c.doubles(36 + 6 + 36)
        return [((frame, child), st, {"position": pos, "orientation": ori})]
    if msgtype == POSE_STAMPED:
        return [((frame, ""), st, {"position": c.doubles(3), "orientation": c.doubles(4)})]
    raise ValueError(msgtype)


def _layout(msgtype: str, raw):
    """(records, fixed byte mask) of a little-endian CDR message, or None if it is not one."""
    if len(raw) < 12 or bytes(raw[:2]) != b"\x00\x01":
        return None
    c = _Cursor(raw)
    try:
        recs = _records(msgtype, c)
    except (struct.error, ValueError):
        return None
    if c.o > len(raw) or len(raw) - c.o > 3:
        return None
    fixed = np.ones(len(raw), bool)
    for a, b in c.variable:
        fixed[a:b] = False
    return recs, fixed


def _f8(mat: np.ndarray, off: int, n: int) -> np.ndarray:
    return np.ascontiguousarray(mat[:, off:off + 8 * n]).view("<f8")


def _stamps(mat: np.ndarray, off: int) -> np.ndarray:
    sec = np.ascontiguousarray(mat[:, off:off + 4]).view("<i4")[:, 0].astype(np.int64)
    nsec = np.ascontiguousarray(mat[:, off + 4:off + 8]).view("<u4")[:, 0].astype(np.int64)
    return sec * NS + nsec


def _from_message(msgtype: str, msg) -> list[tuple[tuple, int, dict]]:
    """The records of a deserialised message (the slow path; also ROS 1): (key, stamp ns, fields)."""
    def ns(h):
        return int(h.stamp.sec) * NS + int(h.stamp.nanosec)

    def pose(p, o):
        return {"position": np.array([p.x, p.y, p.z], float), "orientation": np.array([o.x, o.y, o.z, o.w], float)}

    if msgtype == TF_MESSAGE:
        return [((t.header.frame_id, t.child_frame_id), ns(t.header), pose(t.transform.translation, t.transform.rotation))
                for t in msg.transforms]
    if msgtype == JOINT_STATE:
        return [(tuple(msg.name), ns(msg.header), {"position": np.asarray(msg.position, float),
                                                   "velocity": np.asarray(msg.velocity, float)})]
    if msgtype == IMU:
        w = msg.angular_velocity
        return [((msg.header.frame_id,), ns(msg.header), {"angular_velocity": np.array([w.x, w.y, w.z], float)})]
    if msgtype == ODOMETRY:
        return [((msg.header.frame_id, msg.child_frame_id), ns(msg.header), pose(msg.pose.pose.position, msg.pose.pose.orientation))]
    return [((msg.header.frame_id, ""), ns(msg.header), pose(msg.pose.position, msg.pose.orientation))]


def decode(msgtype: str, raws: list, deserialize, cdr: bool = True) -> list[tuple[tuple, np.ndarray, np.ndarray, dict]]:
    """Decode a chunk of raw messages of one type into groups (key, message indices, stamps ns,
    {field: (m, count) array}); same-layout CDR messages (``cdr``: a ROS 2 bag) at once with numpy,
    the rest (and every ROS 1 message) through ``deserialize(raw)`` (the library's deserialiser)."""
    lengths = np.fromiter(map(len, raws), np.int64, len(raws))
    groups, slow = [], []
    if not cdr:
        slow, lengths = list(range(len(raws))), lengths[:0]
    for L in np.unique(lengths):
        idx = np.flatnonzero(lengths == L)
        lay = _layout(msgtype, raws[idx[0]])
        if lay is None:
            slow.extend(idx.tolist())
            continue
        recs, fixed = lay
        mat = np.frombuffer(b"".join([raws[i] for i in idx]), np.uint8).reshape(idx.size, int(L))
        ok = np.all(mat[:, fixed] == mat[0, fixed], axis=1)
        if not ok.all():
            slow.extend(idx[~ok].tolist())
            idx, mat = idx[ok], mat[ok]
        for key, st, flds in recs:
            groups.append((key, idx, _stamps(mat, st), {k: _f8(mat, o, n) for k, (o, n) in flds.items()}))
    by_key: dict = {}
    for i in slow:
        for key, st, flds in _from_message(msgtype, deserialize(raws[i])):
            shape = tuple(len(v) for v in flds.values())
            by_key.setdefault((key, shape), []).append((i, st, flds))
    for (key, _), items in by_key.items():
        groups.append((key, np.array([i for i, _, _ in items]), np.array([s for _, s, _ in items], np.int64),
                       {k: np.stack([f[k] for _, _, f in items]) for k in items[0][2]}))
    return groups


# ----------------------------------------------------------------------------------------------
# Reading
# ----------------------------------------------------------------------------------------------
def typestore():
    """The message definitions used to write bags (and to read bags that carry none)."""
    from rosbags.typesys import Stores, get_typestore
    return get_typestore(Stores.ROS2_HUMBLE)


@dataclass
class BagRead:
    log: logs.Log                         # t (s from the first encoder stamp), rates, steering, truth
    imu_yaw_rate: np.ndarray | None       # rad/s on the encoder stamps
    info: dict = field(default_factory=dict)
    t0_ns: int = 0                        # the first encoder stamp (ns)


class _Stream:
    """Stamps and values of one quantity, appended chunk by chunk."""

    def __init__(self):
        self.t, self.v, self.order = [], [], []

    def add(self, t, v, order):
        self.t.append(t)
        self.v.append(v)
        self.order.append(order)

    def __len__(self):
        return sum(len(t) for t in self.t)

    def arrays(self):
        if not self.t:
            return np.zeros(0, np.int64), np.zeros((0,) + (() if not self.v else self.v[0].shape[1:]))
        t, v, o = np.concatenate(self.t), np.concatenate(self.v), np.concatenate(self.order)
        self.t, self.v, self.order = [], [], []            # the pieces are not needed any more
        if o.size > 1 and np.any(np.diff(o) < 0):          # back into the order of the bag
            k = np.argsort(o, kind="stable")
            t, v = t[k], v[k]
        return t, v


def _ordered(t: np.ndarray, v: np.ndarray, what: str, info: dict):
    """Sort a stream by time; count out-of-order messages and drop repeated stamps (reported)."""
    late = int(np.sum(t[1:] < np.maximum.accumulate(t)[:-1])) if t.size > 1 else 0
    k = np.argsort(t, kind="stable")
    t, v = t[k], v[k]
    keep = np.concatenate([[True], np.diff(t) > 0]) if t.size else np.zeros(0, bool)
    info[what] = {"messages": int(t.size), "out_of_order": late, "repeated_stamps": int(t.size - keep.sum())}
    return t[keep], v[keep]


def _on(t_src: np.ndarray, v_src: np.ndarray, t_dst: np.ndarray) -> np.ndarray:
    """Values of a stream on other stamps: the same values if the stamps are the same, else linear
    interpolation (held at the ends)."""
    if t_src.shape == t_dst.shape and np.array_equal(t_src, t_dst):
        return v_src
    ref = t_dst[0] if t_dst.size else 0                   # ns since an epoch: float64 resolves them only
    return np.interp((t_dst - ref).astype(float), (t_src - ref).astype(float), v_src)   # to ~0.2 us


def _bag_error(path, exc) -> InputError:
    text = " ".join(str(a) for a in getattr(exc, "args", ()) if str(a)) or type(exc).__name__
    return InputError(f"{path}: not a readable ROS bag (or truncated): {text.splitlines()[0][:200]}")


def _read_errors():
    import apsw
    from rosbags.highlevel import AnyReaderError
    from rosbags.rosbag1 import ReaderError as R1
    from rosbags.rosbag2 import ReaderError as R2
    from rosbags.serde import SerdeError
    from rosbags.typesys.base import TypesysError
    return (AnyReaderError, R1, R2, SerdeError, TypesysError, apsw.Error, struct.error, EOFError, OSError,
            KeyError, IndexError, ValueError, UnicodeDecodeError, AssertionError)


def read_bag(path: str | Path, cfg: RosConfig = RosConfig(), *, record_time: bool = False, progress=None,
             total=None) -> BagRead:
    """Read a bag (a ROS 2 bag folder or its .db3 / .mcap file, or a ROS 1 .bag file) into a sensor
    log on the encoder stamps; ``total(n)`` is told how many messages will be read, ``progress(n)``
    is called with the messages read."""
    from rosbags.highlevel import AnyReader
    path = Path(path)
    if not path.exists():
        raise InputError(f"cannot read bag {path}: no such file or folder")
    if path.is_dir() and not (path / "metadata.yaml").is_file():
        raise InputError(f"{path}: not a ROS 2 bag folder (it has no metadata.yaml)")
    errors = _read_errors()
    bag = path
    if path.is_file() and path.suffix in (".db3", ".mcap") and (path.parent / "metadata.yaml").exists():
        bag = path.parent
    try:
        reader = AnyReader([bag], default_typestore=typestore())
        reader.open()
    except errors as exc:
        raise _bag_error(path, exc) from None
    # the cyclic garbage collector would walk the chunk's ~65 000 message tuples again and again
    # (a third of the reading time); reading makes no reference cycles, so it pauses meanwhile
    collecting = gc.isenabled()
    gc.disable()
    try:
        return _read(reader, path, cfg, record_time, progress, total)
    except InputError:
        raise
    except errors as exc:
        raise _bag_error(path, exc) from None
    finally:
        if collecting:
            gc.enable()
        try:
            reader.close()
        except errors:
            pass


def _topic(reader, path, name: str, types: tuple, required: bool):
    conns = [c for c in reader.connections if c.topic == name]
    if not conns:
        if required:
            have = ", ".join(sorted({c.topic for c in reader.connections})) or "none"
            raise InputError(f"{path}: no topic {name!r} in the bag (topics: {have})")
        return None
    bad = [c.msgtype for c in conns if c.msgtype not in types]
    if bad:
        raise InputError(f"{path}: topic {name!r} carries {bad[0]}, expected {' or '.join(types)}")
    return conns


def _read(reader, path: Path, cfg: RosConfig, record_time: bool, progress, total) -> BagRead:
    js = _topic(reader, path, cfg.joint_topic, (JOINT_STATE,), True)
    imu = _topic(reader, path, cfg.imu_topic, (IMU,), "imu" in cfg.required)
    truth = _topic(reader, path, cfg.truth_topic, TRUTH_TYPES, "truth" in cfg.required)
    conns = js + (imu or []) + (truth or [])
    role = {c.id: ("js" if c in js else "imu" if imu and c in imu else "truth") for c in conns}
    if total:
        total(sum(c.msgcount for c in conns))
    joints = {cfg.right_wheel: "right", cfg.left_wheel: "left", cfg.steering: "steer"}
    streams = {k: _Stream() for k in ("right", "left", "steer", "right_pos", "left_pos", "imu", "truth")}
    seen_names: set = set()
    counts = {"js": 0, "imu": 0, "truth": 0}

    def flush(c, raws, rec):
        mt = c.msgtype
        for key, idx, st, f in decode(mt, raws, lambda raw: reader.deserialize(raw, mt), cdr=reader.is2):
            t = rec[idx] if record_time else st
            order = rec[idx]                      # the bag's order: its record time
            r = role[c.id]
            if r == "js":
                seen_names.update(key)
                for j, name in enumerate(key):
                    which = joints.get(name)
                    if which is None:
                        continue
                    pos, vel = f["position"], f["velocity"]
                    if which == "steer":
                        if pos.shape[1] != len(key):
                            raise InputError(f"{path}: {cfg.joint_topic}: joint {name!r} has no position (the "
                                             f"steering angle): {pos.shape[1]} positions for {len(key)} joints")
                        streams["steer"].add(t, pos[:, j], order)
                    elif vel.shape[1] == len(key):
                        streams[which].add(t, vel[:, j], order)
                    elif vel.shape[1] == 0 and pos.shape[1] == len(key):
                        streams[which + "_pos"].add(t, pos[:, j], order)
                    else:
                        raise InputError(f"{path}: {cfg.joint_topic}: joint {name!r} has no velocity: "
                                         f"{vel.shape[1]} velocities for {len(key)} joints")
            elif r == "imu":
                streams["imu"].add(t, f["angular_velocity"][:, 2], order)
            else:
                if mt == TF_MESSAGE and (key[1] != cfg.base_frame or (cfg.truth_frame and key[0] != cfg.truth_frame)):
                    continue
                if mt == ODOMETRY and key[1] and key[1] != cfg.base_frame:
                    continue
                yaw = quaternion_to_yaw(f["orientation"])
                streams["truth"].add(t, np.column_stack([f["position"][:, :2], yaw]), order)

    # one connection after the other, CHUNK messages at a time (islice and list run in C): every
    # stream is sorted by time afterwards, so the bag's interleaving of topics is not needed
    for c in conns:
        it = c.owner.messages(connections=[c])     # the connection's own bag reader: no merge of bags
        while True:
            batch = list(islice(it, CHUNK))
            if not batch:
                break
            counts[role[c.id]] += len(batch)
            _, recs, raws = zip(*batch)
            flush(c, raws, np.array(recs, np.int64))
            if progress:
                progress(len(batch))
    return _assemble(path, cfg, streams, seen_names, counts, record_time, imu is not None, truth)


def _assemble(path, cfg, streams, seen_names, counts, record_time, has_imu, truth) -> BagRead:
    topic = cfg.joint_topic
    if counts["js"] == 0:
        raise InputError(f"{path}: topic {topic!r} has no messages")
    for name, which in ((cfg.right_wheel, "right"), (cfg.left_wheel, "left"), (cfg.steering, "steer")):
        if not len(streams[which]) and not len(streams.get(which + "_pos", ())):
            raise InputError(f"{path}: {topic}: joint {name!r} is in no JointState message "
                             f"(joints: {', '.join(sorted(seen_names)) or 'none'})")
    info = {"file": str(path), "timestamps": "record" if record_time else "header", "streams": {}}
    st = info["streams"]
    wheels = {}
    for which in ("right", "left"):
        if len(streams[which]):
            t, v = _ordered(*streams[which].arrays(), f"{which}_wheel", st)
        else:                                   # positions only: rate = difference over the period
            t, p = _ordered(*streams[which + "_pos"].arrays(), f"{which}_wheel", st)
            st[f"{which}_wheel"]["rate_from_position"] = True
            v = np.concatenate([[0.0], np.diff(p) / (np.diff(t) * 1e-9)]) if t.size else p
        wheels[which] = (t, v)
    ts, vs = _ordered(*streams["steer"].arrays(), "steering", st)
    tr = wheels["right"][0]
    for key, s in st.items():
        if s["messages"] > 1 and s["repeated_stamps"] * 2 > s["messages"]:
            raise InputError(f"{path}: {topic}: {s['repeated_stamps']} of {s['messages']} {key.replace('_', ' ')} "
                             f"messages repeat a stamp: the header stamps are not set; use the record time "
                             f"(--record-time)")
    if tr.size < logs.MIN_ROWS:
        raise InputError(f"{path}: {topic}: {tr.size} samples of joint {cfg.right_wheel!r}; a log needs at least "
                         f"{logs.MIN_ROWS}")
    t0 = int(tr[0])
    t = (tr - t0) * 1e-9
    phi1 = -cfg.wheel_sign * wheels["right"][1]
    phi2 = -cfg.wheel_sign * _on(wheels["left"][0], wheels["left"][1], tr)
    beta = cfg.steering_sign * _on(ts, vs, tr) + math.radians(cfg.steering_offset_deg)
    for name, which, vals, raw_t, raw_v, unit, bound, what in (
            (cfg.right_wheel, "right", phi1, tr, wheels["right"][1], "rad/s", logs.BOUNDS["phi1_dot"], "velocity"),
            (cfg.left_wheel, "left", phi2, *wheels["left"], "rad/s", logs.BOUNDS["phi2_dot"], "velocity"),
            (cfg.steering, "steer", beta, ts, vs, "rad", logs.BOUNDS["beta3"], "position")):
        bad = np.flatnonzero(~np.isfinite(raw_v) | (np.abs(raw_v) > bound))
        if bad.size:
            k = bad[0]
            tk = (raw_t[k] - t0) * 1e-9
            why = "is not finite" if not np.isfinite(raw_v[k]) else f"is beyond the plausible range |{what}| <= {bound:g} {unit}"
            raise InputError(f"{path}: {topic}: joint {name!r}: {what} {raw_v[k]:g} {unit} at t = {tk:.6g} s {why}")
    dt = np.diff(t)
    med = float(np.median(dt))
    gaps = np.flatnonzero(dt > GAP_FACTOR * med)
    info.update(samples=int(t.size), duration=float(t[-1]), median_period=med, start_stamp_ns=t0,
                gaps={"count": int(gaps.size), "factor": GAP_FACTOR, "total_s": float(np.sum(dt[gaps] - med)) if gaps.size else 0.0,
                      "longest_s": float(dt[gaps].max()) if gaps.size else 0.0,
                      "first_at_s": [float(t[k]) for k in gaps[:5]]},
                messages=dict(counts), interpolated={
                    "left_wheel": not np.array_equal(wheels["left"][0], tr), "steering": not np.array_equal(ts, tr)})
    imu_rate = None
    if has_imu and len(streams["imu"]):
        ti, wi = _ordered(*streams["imu"].arrays(), "imu", st)
        if not np.all(np.isfinite(wi)):
            k = int(np.flatnonzero(~np.isfinite(wi))[0])
            raise InputError(f"{path}: {cfg.imu_topic}: angular_velocity.z is not finite at t = {(ti[k] - t0) * 1e-9:.6g} s")
        imu_rate = _on(ti, wi, tr)
        info["imu_topic"] = cfg.imu_topic
    truth_arr = None
    if truth is not None:
        if not len(streams["truth"]):
            raise InputError(f"{path}: {cfg.truth_topic}: no ground-truth pose of frame {cfg.base_frame!r}")
        tt, pv = _ordered(*streams["truth"].arrays(), "truth", st)
        if not np.all(np.isfinite(pv)):
            raise InputError(f"{path}: {cfg.truth_topic}: a ground-truth pose is not finite")
        pose = ros_to_pose(pv)
        truth_arr = np.column_stack([_on(tt, pose[:, j], tr) for j in range(3)])
        info.update(truth_topic=cfg.truth_topic, truth_type=truth[0].msgtype,
                    truth_span_s=[float((tt[0] - t0) * 1e-9), float((tt[-1] - t0) * 1e-9)])
    log = logs.Log(t, phi1, phi2, beta, truth_arr, str(path))
    return BagRead(log, imu_rate, info, t0)


# ----------------------------------------------------------------------------------------------
# Writing (ROS 2 bags)
# ----------------------------------------------------------------------------------------------
def check_output_bag(path: str | Path, what: str = "--out-bag", not_same_as=None) -> Path:
    """Refuse, before any work, a bag target that cannot be written: an empty name, a missing or
    read-only folder, an existing file or folder that is not a ROS 2 bag (a bag is replaced)."""
    if str(path).strip() == "":
        raise InputError(f"{what}: empty name")
    path = Path(path)
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise InputError(f"{what} {path}: folder {parent} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise InputError(f"{what} {path}: folder {parent} is not writable")
    if path.exists() and not (path.is_dir() and (path / "metadata.yaml").is_file()):
        raise InputError(f"{what} {path} exists and is not a ROS 2 bag folder: it would be overwritten")
    if not_same_as is not None and path.exists() and Path(not_same_as).exists() and \
            Path(not_same_as).resolve() in (path.resolve(), *path.resolve().iterdir()):
        raise InputError(f"{what} {path} is the input bag {not_same_as}: it would be overwritten")
    return path


class _TemplateWriter:
    """Messages of one topic that differ only in stamps and numbers: one serialised prototype, the
    numbers patched into copies of its bytes with numpy."""

    def __init__(self, writer, store, topic, msgtype, proto):
        self.w, self.conn = writer, writer.add_connection(topic, msgtype, typestore=store)
        raw = np.frombuffer(bytes(store.serialize_cdr(proto, msgtype)), np.uint8)
        recs, _ = _layout(msgtype, raw)
        self.raw, self.recs = raw, recs

    def write(self, stamps_ns: np.ndarray, values: list[dict]):
        """values[i]: {field: (m, count)} of record i of the message."""
        m = stamps_ns.size
        mat = np.tile(self.raw, (m, 1))
        sec, nsec = (stamps_ns // NS).astype("<i4"), (stamps_ns % NS).astype("<u4")
        for (_, st, flds), vals in zip(self.recs, values):
            mat[:, st:st + 4] = sec.view(np.uint8).reshape(m, 4)
            mat[:, st + 4:st + 8] = nsec.view(np.uint8).reshape(m, 4)
            for k, (o, n) in flds.items():
                if k in vals:
                    mat[:, o:o + 8 * n] = np.ascontiguousarray(vals[k], "<f8").view(np.uint8).reshape(m, 8 * n)
        buf, L, write, conn = mat.tobytes(), mat.shape[1], self.w.write, self.conn
        for i, ns in enumerate(stamps_ns.tolist()):
            write(conn, ns, buf[i * L:(i + 1) * L])


def _write_bag(path: Path, storage: str, fill):
    """Write a ROS 2 bag atomically: into a temporary folder beside the target, then renamed."""
    from rosbags.rosbag2 import StoragePlugin, Writer
    if storage not in STORAGES:
        raise InputError(f"unknown bag storage {storage!r} ({', '.join(STORAGES)})")
    path = Path(path)
    tmp = Path(tempfile.mkdtemp(prefix=f".{path.name}.", dir=path.parent if str(path.parent) else "."))
    try:
        target = tmp / path.name
        with Writer(target, version=9, storage_plugin=StoragePlugin[storage.upper()]) as w:
            fill(w, typestore())
        if path.exists():
            shutil.rmtree(path)
        os.replace(target, path)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return path


def _chunks(n: int):
    for a in range(0, n, CHUNK):
        yield slice(a, min(a + CHUNK, n))


def _stamps_ns(t: np.ndarray, t0_ns: int) -> np.ndarray:
    return t0_ns + np.round(np.asarray(t, float) * 1e9).astype(np.int64)


def write_sensor_bag(path, log: logs.Log, cfg: RosConfig = RosConfig(), *, storage: str = "mcap",
                     yaw_rate: np.ndarray | None = None, body_velocity: np.ndarray | None = None,
                     t0_ns: int = 0, progress=None) -> dict:
    """A sensor log as a ROS 2 bag: JointState (wheel velocities and angles, the steering angle),
    optionally Imu (yaw rate) and the truth as Odometry (pose; twist from ``body_velocity``, (3, n)
    in R).  The inverse of ``read_bag`` for the log's numbers."""
    from rosbags.typesys.stores.ros2_humble import (builtin_interfaces__msg__Time as Time,
                                                    std_msgs__msg__Header as Header)
    n = log.t.size
    st = _stamps_ns(log.t, t0_ns)
    dt = np.diff(log.t, prepend=log.t[0])
    vel = np.column_stack([-cfg.wheel_sign * log.phi1, -cfg.wheel_sign * log.phi2,
                           np.zeros(n)])
    ang = np.column_stack([np.cumsum(vel[:, 0] * dt), np.cumsum(vel[:, 1] * dt),
                           cfg.steering_sign * (log.beta - math.radians(cfg.steering_offset_deg))])
    counts = {}

    def fill(w, store):
        T = store.types
        hdr = Header(stamp=Time(sec=0, nanosec=0), frame_id=cfg.base_frame)
        jsw = _TemplateWriter(w, store, cfg.joint_topic, JOINT_STATE, T[JOINT_STATE](
            header=hdr, name=[cfg.right_wheel, cfg.left_wheel, cfg.steering], position=np.zeros(3),
            velocity=np.zeros(3), effort=np.zeros(0)))
        writers = [(jsw, lambda s: [{"position": ang[s], "velocity": vel[s]}])]
        counts[cfg.joint_topic] = n
        if yaw_rate is not None:
            V3, Q = T["geometry_msgs/msg/Vector3"], T["geometry_msgs/msg/Quaternion"]
            unknown = np.zeros(9)
            unknown[0] = -1.0                      # REP 145: covariance[0] = -1, the field is not provided
            imw = _TemplateWriter(w, store, cfg.imu_topic, IMU, T[IMU](
                header=hdr, orientation=Q(x=0.0, y=0.0, z=0.0, w=1.0), orientation_covariance=unknown,
                angular_velocity=V3(x=0.0, y=0.0, z=0.0), angular_velocity_covariance=np.zeros(9),
                linear_acceleration=V3(x=0.0, y=0.0, z=0.0), linear_acceleration_covariance=unknown.copy()))
            w3 = np.column_stack([np.zeros(n), np.zeros(n), yaw_rate])
            writers.append((imw, lambda s: [{"angular_velocity": w3[s]}]))
            counts[cfg.imu_topic] = n
        if log.has_truth:
            pr = pose_to_ros(log.truth)
            bv = body_velocity if body_velocity is not None else np.zeros((3, n))
            tw = body_to_ros(bv).T
            odw = _odometry_writer(w, store, cfg.truth_topic, "world", cfg.base_frame)
            writers.append((odw, lambda s: [_odometry_values(pr[s], tw[s], None)]))
            counts[cfg.truth_topic] = n
        for s in _chunks(n):
            for wr, vals in writers:
                wr.write(st[s], vals(s))
            if progress:
                progress((s.stop - s.start) * len(writers))

    _write_bag(path, storage, fill)
    return {"bag": str(path), "storage": storage, "messages": counts}


def _odometry_writer(w, store, topic, frame, child):
    from rosbags.typesys.stores.ros2_humble import (builtin_interfaces__msg__Time as Time,
                                                    std_msgs__msg__Header as Header)
    T = store.types
    P, Q, V3 = T["geometry_msgs/msg/Point"], T["geometry_msgs/msg/Quaternion"], T["geometry_msgs/msg/Vector3"]
    proto = T[ODOMETRY](header=Header(stamp=Time(sec=0, nanosec=0), frame_id=frame), child_frame_id=child,
                        pose=T["geometry_msgs/msg/PoseWithCovariance"](
                            pose=T["geometry_msgs/msg/Pose"](position=P(x=0.0, y=0.0, z=0.0),
                                                             orientation=Q(x=0.0, y=0.0, z=0.0, w=1.0)),
                            covariance=np.zeros(36)),
                        twist=T["geometry_msgs/msg/TwistWithCovariance"](
                            twist=T["geometry_msgs/msg/Twist"](linear=V3(x=0.0, y=0.0, z=0.0),
                                                               angular=V3(x=0.0, y=0.0, z=0.0)),
                            covariance=np.zeros(36)))
    wr = _TemplateWriter(w, store, topic, ODOMETRY, proto)
    # the pose record ends with the orientation; pose covariance, twist and twist covariance follow
    (_, _, flds), = wr.recs
    o = flds["orientation"][0] + 32
    wr.recs[0][2].update({"pose_covariance": (o, 36), "twist": (o + 288, 6), "twist_covariance": (o + 336, 36)})
    return wr


def _odometry_values(pr: np.ndarray, tw: np.ndarray, twist_cov: np.ndarray | None) -> dict:
    """The numbers of Odometry messages from ROS poses (m, 3), twists (m, 3: linear x, y, angular z)
    and twist covariances (m, 3, 3) of those three."""
    m = pr.shape[0]
    twist = np.zeros((m, 6))
    twist[:, 0], twist[:, 1], twist[:, 5] = tw[:, 0], tw[:, 1], tw[:, 2]
    out = {"position": np.column_stack([pr[:, 0], pr[:, 1], np.zeros(m)]), "orientation": yaw_to_quaternion(pr[:, 2]),
           "twist": twist}
    if twist_cov is not None:
        c = np.zeros((m, 6, 6))
        ix = [0, 1, 5]
        c[:, np.ix_(ix, ix)[0], np.ix_(ix, ix)[1]] = twist_cov
        out["twist_covariance"] = c.reshape(m, 36)
    return out


def write_odometry_bag(path, t_ns: np.ndarray, poses: np.ndarray, vel: np.ndarray, cov: np.ndarray | None,
                       cfg: RosConfig = RosConfig(), *, storage: str = "mcap", progress=None) -> dict:
    """Estimated odometry as a ROS 2 bag: nav_msgs/Odometry (pose, twist in base_link and, for the
    Kalman filters, the twist covariance) and tf2_msgs/TFMessage odom -> base_link, one of each per
    encoder sample.  poses (n, 3) and vel (3, n) in the project's frames; cov (n, 3, 3) of
    (v_x, v_y, omega) or None."""
    from rosbags.typesys.stores.ros2_humble import (builtin_interfaces__msg__Time as Time,
                                                    std_msgs__msg__Header as Header)
    n = t_ns.size
    pr = pose_to_ros(poses)
    tw = body_to_ros(vel).T
    tcov = None if cov is None else _T_BODY @ cov @ _T_BODY.T

    def fill(w, store):
        T = store.types
        odw = _odometry_writer(w, store, cfg.odom_topic, cfg.odom_frame, cfg.base_frame)
        tf = T["geometry_msgs/msg/TransformStamped"](
            header=Header(stamp=Time(sec=0, nanosec=0), frame_id=cfg.odom_frame), child_frame_id=cfg.base_frame,
            transform=T["geometry_msgs/msg/Transform"](translation=T["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0),
                                                       rotation=T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0)))
        tfw = _TemplateWriter(w, store, cfg.tf_topic, TF_MESSAGE, T[TF_MESSAGE](transforms=[tf]))
        for s in _chunks(n):
            vals = _odometry_values(pr[s], tw[s], None if tcov is None else tcov[s])
            odw.write(t_ns[s], [vals])
            tfw.write(t_ns[s], [{"position": vals["position"], "orientation": vals["orientation"]}])
            if progress:
                progress(2 * (s.stop - s.start))

    _write_bag(path, storage, fill)
    return {"bag": str(path), "storage": storage, "messages": {cfg.odom_topic: n, cfg.tf_topic: n},
            "frames": [cfg.odom_frame, cfg.base_frame]}


def load_config(robot_file: str | Path, **overrides) -> RosConfig:
    """The RosConfig of a robot file's ``[ros]`` table (defaults without one), then the overrides."""
    from ..core.fileio import read_toml
    return config_from_table(read_toml(robot_file).get("ros"), str(robot_file), **overrides)
