"""Command-line options and glue of the ROS bag path (``pysim.wmr.rosbag``) for ``estimate``,
``simulate-forklift`` and ``slip-benchmark``."""

from __future__ import annotations

import sys

from ..core.errors import InputError

__all__ = ["add_read_arguments", "add_write_arguments", "config", "read", "progress_bar", "warn_gaps"]


def add_read_arguments(g, required_note: str = ""):
    """Topics, joints and the time source of a bag that is read."""
    g.add_argument("--joints", metavar="RIGHT,LEFT,STEERING",
                   help="JointState joint names of the right drive wheel (wheel 1), the left one and the steering "
                        "(default: the robot file's [ros] table, else right_wheel_joint,left_wheel_joint,steering_joint)")
    g.add_argument("--joint-topic", metavar="TOPIC", help="sensor_msgs/JointState topic (default /joint_states)")
    g.add_argument("--imu-topic", metavar="TOPIC",
                   help="sensor_msgs/Imu topic of the yaw rate (default /imu/data, used when the bag has it; "
                        "named here, it must be there)")
    g.add_argument("--truth-topic", metavar="TOPIC",
                   help="ground truth: nav_msgs/Odometry, geometry_msgs/PoseStamped or tf2_msgs/TFMessage (the "
                        "transform to the base frame) (default /ground_truth, used when the bag has it; named "
                        "here, it must be there)")
    g.add_argument("--record-time", action="store_true",
                   help="time the messages by the bag's record time instead of their header stamps")


def add_write_arguments(g):
    """The storage format of a bag that is written."""
    g.add_argument("--bag-storage", choices=["mcap", "sqlite3"], default="mcap",
                   help="storage format of a written ROS 2 bag (default mcap, the ROS 2 default since Iron)")


def config(args):
    """The RosConfig: the robot file's [ros] table, then the command line."""
    from ..wmr import forklift, rosbag
    right = left = steer = None
    if getattr(args, "joints", None):
        names = [s.strip() for s in args.joints.split(",")]
        if len(names) != 3 or not all(names):
            raise InputError(f"--joints expects RIGHT,LEFT,STEERING (three joint names), got {args.joints!r}")
        right, left, steer = names
    required = tuple(k for k in ("imu", "truth") if getattr(args, f"{k}_topic", None))
    return rosbag.load_config(getattr(args, "robot", None) or forklift.DEFAULT_FILE, right_wheel=right,
                              left_wheel=left, steering=steer, joint_topic=getattr(args, "joint_topic", None),
                              imu_topic=getattr(args, "imu_topic", None), truth_topic=getattr(args, "truth_topic", None),
                              required=required)


def progress_bar(args, desc: str, total=None):
    """A tqdm bar counting messages on stderr (off with --json or when stderr is no terminal)."""
    from tqdm import tqdm
    return tqdm(total=total, desc=desc, unit="msg", unit_scale=True,
                disable=getattr(args, "json", False) or not sys.stderr.isatty())


def read(args, path, cfg):
    """Read one bag with a progress bar; gaps and out-of-order messages are reported on stderr."""
    from ..wmr import rosbag
    with progress_bar(args, f"reading {path}") as bar:
        def total(n):
            bar.total = n
            bar.refresh()
        br = rosbag.read_bag(path, cfg, record_time=args.record_time, progress=bar.update, total=total)
    warn_gaps(br.info)
    return br


def warn_gaps(info: dict):
    """One stderr line per finding of the read (gaps, out-of-order or repeated stamps)."""
    g = info["gaps"]
    if g["count"]:
        sys.stderr.write(f"warning: {info['file']}: {g['count']} gaps in the encoder stream (periods above "
                         f"{g['factor']:g} x the median {1e3 * info['median_period']:.3g} ms; longest {g['longest_s']:.3g} s, "
                         f"first at t = {g['first_at_s'][0]:.6g} s): the velocity at the end of a gap is held over it\n")
    for key, s in info["streams"].items():
        if s["out_of_order"] or s["repeated_stamps"]:
            sys.stderr.write(f"warning: {info['file']}: {key.replace('_', ' ')}: {s['out_of_order']} messages out of "
                             f"order (sorted by time), {s['repeated_stamps']} repeated stamps (dropped)\n")
