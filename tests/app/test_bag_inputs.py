"""Bad ROS bags and bag options: one line on stderr that names the topic, joint or file, exit
status 2, no traceback and no new file (like tests/app/test_malformed_inputs.py, which has the
other commands' cases)."""

from __future__ import annotations

import contextlib
import io
import shutil
from pathlib import Path

import numpy as np
import pytest

from bagutil import NS, imu, joint_state, write_ros2
from pysim.app.cli import main

T0 = 1_700_000_000 * NS
JOINTS = ("right_wheel_joint", "left_wheel_joint", "steering_joint")


def _js(n=50, vel=lambda k: [5.0, 5.2, 0.0], stamp=lambda k: T0 + k * 10_000_000, names=JOINTS):
    return [("/joint_states", T0 + k * 10_000_000, joint_state(stamp(k), names, [0.0, 0.0, 0.1], vel(k)))
            for k in range(n)]


@pytest.fixture(scope="module")
def bags(tmp_path_factory):
    d = tmp_path_factory.mktemp("bags")
    write_ros2(d / "good", _js())
    write_ros2(d / "imu_only", [("/imu/data", T0 + k, imu(T0 + k, 0.1)) for k in range(20)])
    write_ros2(d / "wrong_type", [("/joint_states", T0 + k, imu(T0 + k, 0.1)) for k in range(20)])
    write_ros2(d / "nan", _js(vel=lambda k: [float("nan") if k == 17 else 5.0, 5.0, 0.0]))
    write_ros2(d / "absurd", _js(vel=lambda k: [5.0, 3e5 if k == 20 else 5.0, 0.0]))
    write_ros2(d / "unstamped", _js(stamp=lambda k: 0))
    write_ros2(d / "short", _js(n=4))
    write_ros2(d / "no_velocity_count", [("/joint_states", T0 + k, joint_state(T0 + k * 10_000_000, JOINTS, [0, 0, 0], [1.0]))
                                         for k in range(20)])
    from rosbags.rosbag2 import Writer
    from bagutil import STORE
    with Writer(d / "empty", version=9) as w:                   # a topic, no messages
        w.add_connection("/joint_states", "sensor_msgs/msg/JointState", typestore=STORE)
    shutil.copytree(d / "good", d / "truncated")
    db = d / "truncated" / "good.db3"
    (d / "truncated" / "truncated.db3").write_bytes((db.read_bytes())[:3000])
    db.unlink()
    (d / "truncated" / "metadata.yaml").write_text((d / "truncated" / "metadata.yaml").read_text().replace("good.db3", "truncated.db3"))
    (d / "text.mcap").write_text("not a bag\n")
    (d / "plain_folder").mkdir()
    (d / "exists.txt").write_text("x\n")
    (d / "badros.toml").write_text(Path(__file__).resolve().parents[2].joinpath(
        "examples/robots/tricycle_forklift.toml").read_text().replace('odom_frame = "odom"', 'odom_frame = "odom"\nspeed_of_light = 3e8'))
    return d


E = ["estimate", "--bag"]
CASES = {
    # (argv, the words the message must hold)
    "no such bag": (E + ["missing_bag"], ["cannot read bag missing_bag", "no such file"]),
    "missing topic": (E + ["imu_only"], ["imu_only", "no topic '/joint_states'", "/imu/data"]),
    "topic of another type": (E + ["wrong_type"], ["topic '/joint_states' carries sensor_msgs/msg/Imu", "JointState"]),
    "joint not in the message": (E + ["good", "--joints", "r_joint,left_wheel_joint,steering_joint"],
                                 ["joint 'r_joint' is in no JointState message", "right_wheel_joint"]),
    "NaN rate": (E + ["nan"], ["/joint_states", "joint 'right_wheel_joint'", "velocity nan rad/s", "t = 0.17 s", "not finite"]),
    "absurd rate": (E + ["absurd"], ["joint 'left_wheel_joint'", "300000 rad/s", "t = 0.2 s", "plausible range"]),
    "velocities missing for the joints": (E + ["no_velocity_count"], ["joint 'right_wheel_joint' has no velocity", "1 velocities for 3 joints"]),
    "header stamps not set": (E + ["unstamped"], ["repeat a stamp", "--record-time"]),
    "too few samples": (E + ["short"], ["4 samples", "at least 10"]),
    "bag without messages": (E + ["empty"], ["empty", "topic '/joint_states' has no messages"]),
    "truncated bag": (E + ["truncated"], ["truncated", "not a readable ROS bag"]),
    "not a bag file": (E + ["text.mcap"], ["text.mcap", "not a readable ROS bag"]),
    "folder that is no bag": (E + ["plain_folder"], ["plain_folder", "not a ROS 2 bag folder", "metadata.yaml"]),
    "missing optional topic named": (E + ["good", "--imu-topic", "/imu"], ["no topic '/imu'"]),
    "missing truth named": (E + ["good", "--truth-topic", "/gt"], ["no topic '/gt'"]),
    "two joints": (E + ["good", "--joints", "a,b"], ["--joints expects RIGHT,LEFT,STEERING"]),
    "out-bag onto a file": (E + ["good", "--out-bag", "exists.txt"], ["exists.txt", "not a ROS 2 bag folder"]),
    "out-bag onto the input": (E + ["good", "--out-bag", "good"], ["is the input bag"]),
    "out-bag without a bag": (["estimate", "--log", "exists.txt", "--out-bag", "new"], ["--out-bag writes the odometry of a bag"]),
    "out-bag in a missing folder": (E + ["good", "--out-bag", "nowhere/odo"], ["folder nowhere does not exist"]),
    "unknown [ros] field": (E + ["good", "--robot", "badros.toml"], ["badros.toml", "ros.speed_of_light: unknown field"]),
    "simulate without an output": (["simulate-forklift"], ["--csv FILE and/or --out-bag"]),
    "simulate onto a file": (["simulate-forklift", "--out-bag", "exists.txt"], ["exists.txt", "not a ROS 2 bag folder"]),
    "benchmark on a bag without truth": (["slip-benchmark", "--bag", "good"], ["good", "no ground truth", "/ground_truth"]),
    "benchmark test bags only": (["slip-benchmark", "--test-bag", "good"], ["--test-bag needs training runs"]),
}


def _files(d: Path) -> dict:
    return {str(p.relative_to(d)): p.stat().st_size for p in sorted(d.rglob("*"))}


@pytest.mark.parametrize("name", sorted(CASES))
def test_bad_bag_is_one_line_naming_it_exit_2_and_no_file(name, bags, monkeypatch):
    argv, words = CASES[name]
    monkeypatch.chdir(bags)
    before = _files(bags)
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = main(argv)
    text = err.getvalue()
    assert status == 2, (name, status, text)
    assert text.count("\n") == 1 and text.startswith("error: ") and "Traceback" not in text, (name, text)
    for w in words:
        assert w in text, (name, w, text)
    # only a damaged or foreign file is called unreadable: the other findings name their own rule
    assert ("not a readable ROS bag" in text) == (name in ("truncated bag", "not a bag file")), (name, text)
    assert out.getvalue() == "" and _files(bags) == before, name
