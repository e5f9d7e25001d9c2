"""ROS bags in and out (pysim.wmr.rosbag, ``estimate --bag``, ``simulate-forklift --out-bag``,
``slip-benchmark --bag``).

Oracles: bags written message by message with the rosbags library alone (tests/bagutil.py), the
library's own reader and deserialiser for everything pysim writes, the CSV path for the numbers
(the same J to 1e-9), and the closed-form no-slip drive for the frame conventions."""

from __future__ import annotations

import contextlib
import io
import json
import math

import numpy as np
import pytest

from bagutil import (NS, drive, imu, joint_state, odometry, pose_stamped, tf, write_ros1, write_ros2)
from pysim.app.cli import main
from pysim.wmr import estimators as E, forklift as F, logs, rosbag as RB

FK = F.load()
GEO = E.geometry_from_forklift(FK)
JOINTS = ("right_wheel_joint", "left_wheel_joint", "steering_joint")
T0 = 1_700_000_000 * NS                    # an epoch-like start stamp


def run(argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = main(argv)
    return status, out.getvalue(), err.getvalue()


def run_json(argv):
    status, out, err = run(argv + ["--json"])
    assert status == 0, err
    return json.loads(out), err


@pytest.fixture(scope="module")
def forklift_run(tmp_path_factory):
    """One short synthetic run written by simulate-forklift both as CSV and as bags (MCAP and sqlite3)."""
    d = tmp_path_factory.mktemp("fk")
    base = ["simulate-forklift", "--path", "rectangle", "--size", "0.5", "--seed", "3"]
    out, _ = run_json(base + ["--csv", str(d / "run.csv"), "--out-bag", str(d / "run_mcap")])
    run_json(base + ["--out-bag", str(d / "run_sqlite3"), "--bag-storage", "sqlite3"])
    return d, out


# ----------------------------------------------------------------------------------------------
# Round trip: the bag path gives the CSV path's numbers
# ----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("model", E.MODELS)
@pytest.mark.parametrize("storage", ["mcap", "sqlite3"])
def test_estimate_from_the_bag_gives_the_csv_paths_J(forklift_run, model, storage):
    d, _ = forklift_run
    csv, _ = run_json(["estimate", "--log", str(d / "run.csv"), "--model", model])
    bag, _ = run_json(["estimate", "--bag", str(d / f"run_{storage}"), "--model", model])
    assert bag["samples"] == csv["samples"]
    assert abs(bag["J"] - csv["J"]) < 1e-9 and abs(bag["J_true"] - csv["J_true"]) < 1e-9
    assert np.allclose(bag["final_pose"], csv["final_pose"], rtol=0, atol=1e-7)
    assert bag["bag"]["truth_type"] == RB.ODOMETRY and bag["bag"]["gaps"]["count"] == 0
    # the IMU carries the plant's true yaw rate: the estimate is close to it (not equal: slip, encoders)
    assert 0 < bag["imu"]["yaw_rate_rms_difference"] < 0.1


def test_the_written_sensor_bag_is_valid_ros2_for_the_librarys_reader(forklift_run):
    """Read with rosbags alone (AnyReader and its deserialiser): types, fields and numbers."""
    from rosbags.highlevel import AnyReader
    d, sim = forklift_run
    log = logs.read(d / "run.csv")
    with AnyReader([d / "run_mcap"]) as r:
        types = {c.topic: c.msgtype for c in r.connections}
        assert types == {"/joint_states": RB.JOINT_STATE, "/imu/data": RB.IMU, "/ground_truth": RB.ODOMETRY}
        js = [r.deserialize(raw, c.msgtype) for c, _, raw in r.messages([c for c in r.connections if c.topic == "/joint_states"])]
        gt = [r.deserialize(raw, c.msgtype) for c, _, raw in r.messages([c for c in r.connections if c.topic == "/ground_truth"])]
    assert len(js) == len(gt) == sim["samples"] == log.t.size
    assert all(list(m.name) == list(JOINTS) for m in js)
    vel = np.array([m.velocity for m in js])
    pos = np.array([m.position for m in js])
    stamp = np.array([m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec for m in js])
    # ROS: a positive joint velocity rolls forward; the log's rates are negative going forward
    assert np.allclose(vel[:, 0], -log.phi1, atol=1e-9) and np.allclose(vel[:, 1], -log.phi2, atol=1e-9)
    assert np.allclose(pos[:, 2], log.beta, atol=1e-9) and np.allclose(stamp, log.t, atol=1e-9)
    assert np.mean(vel[:, :2]) > 0
    # ground truth: ROS x = the project's Y, ROS y = -X, yaw = theta (REP 103 axes, x forward)
    x = np.array([m.pose.pose.position.x for m in gt])
    y = np.array([m.pose.pose.position.y for m in gt])
    yaw = np.unwrap([2 * math.atan2(m.pose.pose.orientation.z, m.pose.pose.orientation.w) for m in gt])
    assert np.allclose(x, log.truth[:, 1], atol=1e-9) and np.allclose(y, -log.truth[:, 0], atol=1e-9)
    assert np.allclose(yaw, log.truth[:, 2], atol=1e-9)
    assert {m.header.frame_id for m in gt} == {"world"} and {m.child_frame_id for m in gt} == {"base_link"}


def test_out_bag_is_valid_ros2_odometry_with_the_kalman_covariance(forklift_run, tmp_path):
    from rosbags.highlevel import AnyReader
    d, _ = forklift_run
    out, _ = run_json(["estimate", "--bag", str(d / "run_mcap"), "--model", "kf2", "--out-bag", str(tmp_path / "odo"),
                       "--csv", str(tmp_path / "est.csv"), "--bag-storage", "sqlite3"])
    assert "storage_identifier: sqlite3" in (tmp_path / "odo" / "metadata.yaml").read_text()
    assert (tmp_path / "odo" / "odo.db3").is_file()
    est = np.loadtxt(tmp_path / "est.csv", delimiter=",", skiprows=1)
    with AnyReader([tmp_path / "odo"]) as r:
        assert {c.topic: c.msgtype for c in r.connections} == {"/odom": RB.ODOMETRY, "/tf": RB.TF_MESSAGE}
        od = [r.deserialize(raw, c.msgtype) for c, _, raw in r.messages([c for c in r.connections if c.topic == "/odom"])]
        tfs = [r.deserialize(raw, c.msgtype) for c, _, raw in r.messages([c for c in r.connections if c.topic == "/tf"])]
    assert len(od) == len(tfs) == est.shape[0] == out["samples"]
    assert {(m.header.frame_id, m.child_frame_id) for m in od} == {("odom", "base_link")}
    assert {(m.transforms[0].header.frame_id, m.transforms[0].child_frame_id) for m in tfs} == {("odom", "base_link")}
    x = np.array([m.pose.pose.position.x for m in od])
    y = np.array([m.pose.pose.position.y for m in od])
    tx = np.array([m.transforms[0].transform.translation.x for m in tfs])
    assert np.allclose(x, est[:, 2], atol=1e-9) and np.allclose(y, -est[:, 1], atol=1e-9) and np.allclose(tx, x)
    # the twist covariance is the filter's P (streaming step(), an independent run of the recursion)
    # turned into base_link axes: (forward, left, yaw) = (v_y, -v_x, omega)
    log = RB.read_bag(d / "run_mcap").log
    st = E.Estimator("kf2", GEO, compiled=False)
    for k in range(40):
        st.step(log.phi1[k], log.phi2[k], log.beta[k])
    cov = np.array(od[39].twist.covariance).reshape(6, 6)
    P = st.P
    expect = np.array([[P[1, 1], -P[1, 0], P[1, 2]], [-P[0, 1], P[0, 0], -P[0, 2]], [P[2, 1], -P[2, 0], P[2, 2]]])
    assert np.allclose(cov[np.ix_([0, 1, 5], [0, 1, 5])], expect, rtol=1e-9, atol=1e-15)
    assert np.allclose(od[39].twist.twist.linear.x, st.x[1]) and np.allclose(od[39].twist.twist.linear.y, -st.x[0])
    assert cov[2, 2] == cov[3, 3] == cov[4, 4] == 0


def test_a_robot_driving_forward_in_the_bag_drives_forward_in_the_estimate_and_the_odometry(tmp_path):
    """A bag written by hand in ROS conventions: 1 m/s forward with the rear wheel steered +0.1 rad
    (counter-clockwise: the rear-steered truck turns clockwise), the ground truth as PoseStamped in
    REP 103 axes.  Closed form: the arc."""
    n, dt, v, beta = 300, 0.01, 1.0, 0.1
    t, vr, vl, w, pose = drive(n, dt, v, beta, GEO.r, GEO.l12, GEO.l3)
    msgs = []
    for k in range(n):
        ns = T0 + round(t[k] * 1e9)
        msgs.append(("/joint_states", ns, joint_state(ns, JOINTS, [0.0, 0.0, beta], [vr, vl, 0.0])))
        msgs.append(("/ground_truth", ns, pose_stamped(ns, *pose[k])))
    write_ros2(tmp_path / "fwd", msgs)
    out, _ = run_json(["estimate", "--bag", str(tmp_path / "fwd"), "--csv", str(tmp_path / "fwd.csv"),
                       "--out-bag", str(tmp_path / "odo")])
    assert w < 0
    # the project's frame: at theta = 0 forward is +Y; the truth read from the bag says the same
    log = RB.read_bag(tmp_path / "fwd").log
    assert np.allclose(log.truth[:, 1], pose[:, 0], atol=1e-12) and np.allclose(log.truth[:, 0], -pose[:, 1], atol=1e-12)
    assert np.allclose(log.phi1, -vr) and np.allclose(log.phi2, -vl) and np.allclose(log.beta, beta)
    est = np.loadtxt(tmp_path / "fwd.csv", delimiter=",", skiprows=1)
    assert est[-1, 2] > 2.5 and est[-1, 1] > 0                 # forward (+Y), drifting right (+X): clockwise
    assert out["J_true"] < 1e-9                               # no slip: WLS is exact, and so is the truth
    from rosbags.highlevel import AnyReader
    with AnyReader([tmp_path / "odo"]) as r:
        od = [r.deserialize(raw, c.msgtype) for c, _, raw in r.messages([c for c in r.connections if c.topic == "/odom"])]
    end = od[-1]
    # ROS odometry: forward along +x, turning clockwise to -y, yaw negative; twist forward in base_link
    yaw_end = 2 * math.atan2(end.pose.pose.orientation.z, end.pose.pose.orientation.w)
    assert math.isclose(end.pose.pose.position.x, pose[-1, 0], abs_tol=1e-9)
    assert math.isclose(end.pose.pose.position.y, pose[-1, 1], abs_tol=1e-9) and end.pose.pose.position.y < 0
    assert math.isclose(yaw_end, pose[-1, 2], abs_tol=1e-9) and yaw_end < 0
    assert math.isclose(end.twist.twist.linear.x, v, rel_tol=1e-9) and abs(end.twist.twist.linear.y) < 1e-9
    assert math.isclose(end.twist.twist.angular.z, w, rel_tol=1e-9)


# ----------------------------------------------------------------------------------------------
# Reading: fast decoding, time, synchronisation, other formats
# ----------------------------------------------------------------------------------------------
def test_the_numpy_decoder_agrees_with_the_librarys_deserialiser():
    """Messages of mixed layouts in one chunk (names, frame ids, empty arrays, two transforms)."""
    from bagutil import STORE
    rng = np.random.default_rng(1)
    cases = {
        RB.JOINT_STATE: [joint_state(T0 + k, JOINTS[:3 - k % 2] if k % 3 else ("a", "bb"), rng.normal(size=3 - k % 2) if k % 3 else [],
                                     rng.normal(size=3 - k % 2) if k % 3 else [1.0, 2.0], frame="f" * (k % 4)) for k in range(60)],
        RB.IMU: [imu(T0 + 7 * k, rng.normal(), frame="imu" * (k % 3)) for k in range(30)],
        RB.ODOMETRY: [odometry(T0 + k, *rng.normal(size=3), child="base_link" if k % 2 else "b") for k in range(20)],
        RB.POSE_STAMPED: [pose_stamped(T0 + k, *rng.normal(size=3)) for k in range(20)],
        RB.TF_MESSAGE: [tf(T0 + k, [("odom", "base_link", *rng.normal(size=3))] + ([("map", "odom", 1, 2, 3)] if k % 2 else []))
                        for k in range(20)],
    }
    for mt, msgs in cases.items():
        raws = [bytes(STORE.serialize_cdr(m, mt)) for m in msgs]
        raws[5] = raws[5][:1] + b"\x00" + raws[5][2:] if mt == RB.IMU else raws[5]   # a big-endian-flagged one: slow path
        slow = []
        for i, raw in enumerate(raws):
            for key, st, f in RB._from_message(mt, STORE.deserialize_cdr(bytes(raws[i][:1] + b"\x01" + raws[i][2:]), mt)):
                slow.append((i, key, st, f))
        fast = []
        for key, idx, st, f in RB.decode(mt, raws, lambda raw: STORE.deserialize_cdr(bytes(raw[:1] + b"\x01" + raw[2:]), mt)):
            for j, i in enumerate(idx):
                fast.append((int(i), key, int(st[j]), {k: v[j] for k, v in f.items()}))
        slow.sort(key=lambda r: (r[0], r[1]))
        fast.sort(key=lambda r: (r[0], r[1]))
        assert len(fast) == len(slow), mt
        for a, b in zip(fast, slow):
            assert a[:3] == b[:3], mt
            assert a[3].keys() == b[3].keys() and all(np.array_equal(a[3][k], b[3][k]) for k in a[3]), mt


def _sensor_messages(n, dt=0.01, v=1.0, beta=0.1, jitter=0.0, latency=0.0):
    t, vr, vl, _, pose = drive(n, dt, v, beta, GEO.r, GEO.l12, GEO.l3)
    rng = np.random.default_rng(2)
    out = []
    for k in range(n):
        ns = T0 + round(t[k] * 1e9)
        rec = ns + round((latency + jitter * rng.uniform()) * 1e9)
        out.append(("/joint_states", rec, joint_state(ns, JOINTS, [0.0, 0.0, beta], [vr, vl, 0.0])))
    return t, out


def test_gaps_and_out_of_order_messages_are_reported_not_bridged_silently(tmp_path):
    t, msgs = _sensor_messages(200)
    msgs = [m for k, m in enumerate(msgs) if k not in (50, 51, 52)]          # 30 ms lost
    msgs[100], msgs[101] = (msgs[101][0], msgs[100][1], msgs[101][2]), (msgs[100][0], msgs[101][1], msgs[100][2])
    write_ros2(tmp_path / "gappy", msgs)
    br = RB.read_bag(tmp_path / "gappy")
    s = br.info["streams"]["right_wheel"]
    assert s["out_of_order"] == 1 and s["repeated_stamps"] == 0
    assert br.info["gaps"]["count"] == 1 and math.isclose(br.info["gaps"]["longest_s"], 0.04, abs_tol=1e-9)
    assert math.isclose(br.info["gaps"]["first_at_s"][0], t[49], abs_tol=1e-9)
    assert np.all(np.diff(br.log.t) > 0) and br.log.t.size == 197
    status, _, err = run(["estimate", "--bag", str(tmp_path / "gappy"), "--json"])
    assert status == 0
    assert "1 gaps in the encoder stream" in err and "longest 0.04 s" in err and "1 messages out of order" in err


def test_header_stamps_by_default_record_time_on_request(tmp_path):
    t, msgs = _sensor_messages(100, latency=0.25, jitter=0.004)
    write_ros2(tmp_path / "late", msgs)
    head = RB.read_bag(tmp_path / "late")
    rec = RB.read_bag(tmp_path / "late", record_time=True)
    assert np.allclose(head.log.t, t, atol=1e-12)
    recs = np.array([m[1] for m in msgs])
    assert np.allclose(rec.log.t, (recs - recs[0]) * 1e-9, atol=1e-12) and not np.allclose(rec.log.t, t, atol=1e-4)
    assert rec.info["timestamps"] == "record" and head.info["timestamps"] == "header"


def test_streams_of_other_rates_are_interpolated_onto_the_encoder_stamps(tmp_path):
    """Wheels at 100 Hz; the steering joint in messages of its own at 30 Hz between them, a ramp;
    the IMU at 50 Hz; the truth as TF among other transforms."""
    n = 200
    msgs = []
    for k in range(n):
        ns = T0 + k * 10_000_000
        msgs.append(("/joint_states", ns, joint_state(ns, JOINTS[:2], [], [5.0, 5.0])))
    for k in range(70):
        ns = T0 + 3_000_000 + k * 33_333_333
        msgs.append(("/joint_states", ns, joint_state(ns, ["steering_joint", "lift"], [0.2 * (ns - T0) * 1e-9, 1.0], [])))
    for k in range(101):
        ns = T0 + k * 20_000_000
        msgs.append(("/imu/data", ns, imu(ns, 0.5 * (ns - T0) * 1e-9)))
        msgs.append(("/tf", ns, tf(ns, [("map", "odom", 9.0, 9.0, 1.0), ("odom", "base_link", (ns - T0) * 1e-9, 0.0, 0.0)])))
    write_ros2(tmp_path / "rates", sorted(msgs, key=lambda m: m[1]), storage="mcap")
    br = RB.read_bag(tmp_path / "rates", RB.RosConfig(truth_topic="/tf"))
    t = br.log.t
    inside = (t >= 0.003) & (t <= 0.003 + 69 * 0.033333333)
    assert np.allclose(br.log.beta[inside], 0.2 * t[inside], atol=1e-9)       # a ramp: linear interpolation is exact
    assert np.allclose(br.imu_yaw_rate, 0.5 * t, atol=1e-12)
    assert np.allclose(br.log.truth[:, 1], t, atol=1e-12) and np.allclose(br.log.truth[:, 0], 0)
    assert br.info["interpolated"] == {"left_wheel": False, "steering": True}
    assert np.allclose(br.log.phi1, -5.0)


def test_wheel_rates_from_joint_positions_when_a_bag_has_no_velocities(tmp_path):
    n, w = 100, 4.0
    msgs = [("/joint_states", T0 + k * 10_000_000,
             joint_state(T0 + k * 10_000_000, JOINTS, [w * 0.01 * k, w * 0.01 * k, 0.05], [])) for k in range(n)]
    write_ros2(tmp_path / "pos", msgs)
    br = RB.read_bag(tmp_path / "pos")
    assert br.log.phi1[0] == 0 and np.allclose(br.log.phi1[1:], -w) and np.allclose(br.log.phi2[1:], -w)
    assert br.info["streams"]["right_wheel"]["rate_from_position"]


def test_a_ros1_bag_is_read_like_a_ros2_one(tmp_path):
    t, msgs = _sensor_messages(120)
    write_ros1(tmp_path / "run.bag", msgs)
    write_ros2(tmp_path / "run2", msgs)
    a, b = RB.read_bag(tmp_path / "run.bag"), RB.read_bag(tmp_path / "run2")
    for k in ("t", "phi1", "phi2", "beta"):
        assert np.array_equal(getattr(a.log, k), getattr(b.log, k))


def test_the_ros_table_and_the_command_line_choose_the_joints(tmp_path):
    t, vr, vl, _, _ = drive(150, 0.01, 1.0, 0.1, GEO.r, GEO.l12, GEO.l3)
    names = ("wheel_r", "wheel_l", "rear_steer")
    msgs = [("/js", T0 + round(t[k] * 1e9), joint_state(T0 + round(t[k] * 1e9), names, [0, 0, -0.1], [-vr, -vl, 0]))
            for k in range(150)]
    write_ros2(tmp_path / "other", msgs)
    robot = (F.DEFAULT_FILE.read_text().split("[ros]")[0] +
             '[ros]\nright_wheel = "wheel_r"\nleft_wheel = "wheel_l"\nsteering = "rear_steer"\nwheel_sign = -1\n'
             'steering_sign = -1\njoint_topic = "/js"\n')
    (tmp_path / "fk.toml").write_text(robot)
    a, _ = run_json(["estimate", "--bag", str(tmp_path / "other"), "--robot", str(tmp_path / "fk.toml")])
    cli, _ = run_json(["estimate", "--bag", str(tmp_path / "other"), "--robot", str(tmp_path / "fk.toml"),
                       "--joints", "wheel_r,wheel_l,rear_steer", "--joint-topic", "/js"])
    fwd = RB.read_bag(tmp_path / "other", RB.load_config(tmp_path / "fk.toml")).log
    assert np.allclose(fwd.phi1, -vr) and np.allclose(fwd.beta, 0.1)          # signs flipped by the table
    assert a["final_pose"] == cli["final_pose"] and a["final_pose"][1] > 1.3


def test_slip_benchmark_calibrates_on_several_bags(forklift_run, tmp_path):
    d, _ = forklift_run
    base = ["simulate-forklift", "--path", "eight", "--size", "0.4", "--seed", "5", "--out-bag", str(tmp_path / "b2")]
    run_json(base)
    out, _ = run_json(["slip-benchmark", "--bag", str(d / "run_mcap"), "--bag", str(tmp_path / "b2"),
                       "--test-bag", str(d / "run_sqlite3")])
    assert out["train"] == 2 and out["test"] == 1 and set(out["ranking"]) == set(E.MODELS)
    # the held-out bag is the training run itself in the other storage: the same J
    for m, e in out["estimators"].items():
        assert e["J_test"] >= 0 and e["J_train"] >= 0
    from pysim.wmr import evaluate as V
    logs_ = [RB.read_bag(p).log for p in (d / "run_mcap", tmp_path / "b2")]
    wls = out["estimators"]["wls"]
    assert math.isclose(V.J_of("wls", GEO, logs_, [0, 0], wls["params"]), wls["J_train"], rel_tol=1e-12)
    J_one = V.J_of("wls", GEO, [RB.read_bag(d / "run_sqlite3").log], [0], wls["params"])
    assert math.isclose(J_one, wls["J_test"], rel_tol=1e-12)


def test_the_reports_bag_path_gives_the_tables_J(forklift_run):
    """report.slip_bag_path writes held-out runs as bags and recomputes the table's J from them."""
    from pysim.app.report import slip_bag_path
    from pysim.wmr import evaluate as V
    d, _ = forklift_run
    full = logs.read(d / "run.csv")
    half = logs.Log(full.t[:900], full.phi1[:900], full.phi2[:900], full.beta[:900], full.truth[:900])
    test = V.Dataset("linear", [full, half], [2 * math.pi, 0.0], ["rectangle", "rectangle"], 0.0)
    est = {m: {"params": dict(E.DEFAULTS[m]), "J_test": V.J_of(m, GEO, test.logs, test.net_rotations, E.DEFAULTS[m])}
           for m in E.MODELS}
    out = slip_bag_path(GEO, {"scenarios": {"linear": {"estimators": est}}}, {"linear": (None, test)})
    assert out["runs"] == 2 and out["messages"] == 2 * (full.t.size + 900)
    assert 0 <= out["max_abs_J_difference"] < 1e-9
    # and the check can fail: a table J that the bags do not give is found
    est["wls"]["J_test"] += 1e-6
    assert slip_bag_path(GEO, {"scenarios": {"linear": {"estimators": est}}}, {"linear": (None, test)})["max_abs_J_difference"] > 9e-7


def test_the_bench_measures_reading_a_bag_with_the_wls():
    """``pysim bench``'s bag figure on a 36-second log (structure and counts; no timing asserted)."""
    from pysim.app.bench import bag_throughput
    b = bag_throughput(hours=0.01)
    assert b["samples"] == 3600 and b["messages"] == 7200 and set(b["storages"]) == {"sqlite3", "mcap"}
    for v in b["storages"].values():
        assert v["messages_per_s"] > 0 and v["peak_memory_MB"] > 0 and set(v["estimators_s"]) == set(E.MODELS)
    assert b["messages_per_s"] == b["storages"]["sqlite3"]["messages_per_s"] and isinstance(b["meets_target"], bool)


def test_a_straight_recorded_drive_gets_its_odometry_without_J(tmp_path):
    """J divides by the angle turned: a CSV log that does not turn is refused (it is meant for closed
    paths), a bag still gets its odometry, with J null and the reason."""
    t, vr, vl, _, pose = drive(200, 0.01, 1.5, 0.0, GEO.r, GEO.l12, GEO.l3)
    write_ros2(tmp_path / "straight", [("/joint_states", T0 + round(t[k] * 1e9),
                                        joint_state(T0 + round(t[k] * 1e9), JOINTS, [0, 0, 0], [vr, vl, 0]))
                                       for k in range(200)])
    out, _ = run_json(["estimate", "--bag", str(tmp_path / "straight"), "--out-bag", str(tmp_path / "odo")])
    assert out["J"] is None and "J is undefined" in out["J_note"]
    assert math.isclose(out["final_pose"][1], 1.5 * t[-1], rel_tol=1e-12) and abs(out["final_pose"][0]) < 1e-12
    assert (tmp_path / "odo" / "metadata.yaml").is_file()
