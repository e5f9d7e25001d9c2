"""The climb animation: the Scene's geometry against the model, the GIF (frames, size, atomic
write), and the CLI's --animate option (checked before the simulation, no file on bad input)."""
import json
import math
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

from conftest import ROOT  # noqa: E402

from pysim.app import animate, cli
from pysim.app.animate import frame_size, frame_times, write_gif
from pysim.climb import model
from pysim.climb.inputs import step
from pysim.climb.result import param_vector
from pysim.climb.scene import Scene, resample, scene_from_result
from pysim.climb.simulate import simulate
from pysim.core.errors import InputError

H = 0.016


@pytest.fixture(scope="module")
def result(cart):
    return simulate(cart, H, step(3.92, T0=cart.T0, t_on=cart.t_step))


@pytest.fixture(scope="module")
def scene(result):
    return scene_from_result(result)


def test_the_scene_puts_the_wheel_at_r_minus_c_from_the_corner_and_the_rear_axle_on_its_line(result, scene):
    P = result.params
    assert scene.n == result.t.size and scene.wheel == "front" and not scene.slipping.any()
    assert (scene.r, scene.h, scene.b) == (P.r, H, P.b)
    np.testing.assert_allclose(np.hypot(scene.xW, scene.yW), P.r - result.x[1], rtol=0, atol=1e-12)
    np.testing.assert_allclose(scene.c, result.x[1])
    np.testing.assert_allclose(scene.yO, P.r - H, rtol=0, atol=1e-15)
    np.testing.assert_allclose(np.hypot(scene.xW - scene.xO, scene.yW - scene.yO), P.b, rtol=1e-12)
    np.testing.assert_allclose(np.sin(scene.al) * P.b, scene.yW - scene.yO, atol=1e-12)
    np.testing.assert_allclose(scene.phi, result.x[0, 0] - result.x[0])          # rolling: phi = -th + const
    np.testing.assert_allclose(scene.d, P.r - H - scene.yW, atol=1e-12)
    np.testing.assert_array_equal(scene.torque, result.torque)
    assert scene.phi[-1] > 0                                                   # clockwise while climbing


def test_the_scene_centre_of_mass_is_the_models_output(result, scene):
    P = result.params
    f = model.functions()["outputs"]
    p = param_vector(P, H)
    for k in np.linspace(0, result.t.size - 1, 7).astype(int):
        o = f(q=result.x[:2, k], qd=result.x[2:, k], p=p, contact=result.contact[k], T=result.torque[k])
        assert scene.xB[k] == pytest.approx(float(o["xB"]), abs=1e-12)
        assert scene.yB[k] == pytest.approx(float(o["yB"]), abs=1e-12)
        assert scene.F_N[k] == pytest.approx(float(o["F_N"]), rel=1e-12, abs=1e-9)
    # and by hand: B = W - c_x u + c_y n with the body axis u at the pitch al
    u = np.array([np.cos(scene.al), np.sin(scene.al)])
    n = np.array([-np.sin(scene.al), np.cos(scene.al)])
    B = np.array([scene.xW, scene.yW]) - P.c_x * u + P.c_y * n
    np.testing.assert_allclose(B, [scene.xB, scene.yB], atol=1e-12)


def test_resample_interpolates_and_takes_the_state_after_a_switch(scene):
    t_on = 3.0
    at = resample(scene, [0.0, t_on, scene.t[-1]])
    assert at.torque.tolist() == [0.73, 3.92, 3.92]                  # the step is taken at t_on
    assert at.xW[-1] == scene.xW[-1] and at.xW[0] == scene.xW[0]
    mid = 0.5 * (scene.t[100] + scene.t[101])
    one = resample(scene, [mid])
    assert one.yW[0] == pytest.approx(0.5 * (scene.yW[100] + scene.yW[101]))
    with pytest.raises(InputError):
        resample(scene, [scene.t[-1] + 1.0])


def test_a_scene_refuses_arrays_of_different_lengths(scene):
    fields = {k: getattr(scene, k) for k in ("t", "xW", "yW", "phi", "al", "xO", "yO", "xB", "yB", "c", "d",
                                              "slipping", "F_N", "torque")}
    fields["c"] = fields["c"][:-1]
    with pytest.raises(InputError, match="c has"):
        Scene(**fields, r=scene.r, h=scene.h, b=scene.b)
    with pytest.raises(InputError, match="wheel"):
        Scene(**{**fields, "c": scene.c}, r=scene.r, h=scene.h, b=scene.b, wheel="middle")


def test_frame_times_are_uniform_and_capped():
    t = frame_times(3.0, 3.5, fps=20, speed=0.5, max_frames=1000)
    assert t.size == 21 and t[0] == 3.0 and t[-1] == 3.5
    np.testing.assert_allclose(np.diff(t), 0.025)
    assert frame_times(3.0, 3.5, fps=20, speed=0.5, max_frames=5).size == 5


def test_the_gif_has_the_expected_frames_and_size(scene, tmp_path):
    path = tmp_path / "climb.gif"
    t0, t1 = 3.40, scene.t[-1]
    out = write_gif(scene, path, fps=10, speed=1.0, dpi=20, t_start=t0)
    assert out == path and path.exists()
    expected = frame_times(t0, t1, fps=10, speed=1.0, max_frames=animate.DEFAULT_MAX_FRAMES).size
    assert expected == math.ceil((t1 - t0) / 0.1 - 1e-9) + 1
    with Image.open(path) as im:
        assert im.format == "GIF" and im.is_animated
        assert im.n_frames == expected
        assert im.size == frame_size(20) == (200, 120)
        assert im.info["duration"] == 100
    assert [p.name for p in tmp_path.iterdir()] == ["climb.gif"]            # no temporary file left


def test_slow_motion_and_the_frame_cap(scene, tmp_path):
    path = tmp_path / "slow.gif"
    write_gif(scene, path, fps=10, speed=0.25, dpi=10, t_start=3.5, t_end=3.6)
    with Image.open(path) as im:
        assert im.n_frames == 5                                                 # 0.1 s at 0.025 s a frame
    write_gif(scene, path, fps=10, speed=0.01, dpi=10, t_start=3.5, t_end=3.6, max_frames=3)
    with Image.open(path) as im:
        assert im.n_frames == 3


def test_the_default_range_skips_the_rest_before_the_torque_step(scene):
    t0, t1 = animate.default_time_range(scene)
    assert t0 == pytest.approx(3.0 - animate.LEAD) and t1 == scene.t[-1]


@pytest.mark.parametrize("name", ["climb.png", "climb", "climb.gif.tmp"])
def test_a_path_not_ending_in_gif_is_refused(scene, tmp_path, name):
    with pytest.raises(InputError, match=r"must end in \.gif") as exc:
        write_gif(scene, tmp_path / name, dpi=10)
    assert "\n" not in str(exc.value)
    assert list(tmp_path.iterdir()) == []


def test_a_failed_drawing_leaves_no_file(scene, tmp_path, monkeypatch):
    path = tmp_path / "broken.gif"
    path_old = tmp_path / "old.gif"
    calls = []

    def broken(*args, **kw):
        calls.append(1)
        if len(calls) > 5:
            raise RuntimeError("drawing failed")
        return real(*args, **kw)

    real = animate._spokes
    monkeypatch.setattr(animate, "_spokes", broken)
    with pytest.raises(RuntimeError, match="drawing failed"):
        write_gif(scene, path, fps=10, dpi=10, t_start=3.4)
    assert list(tmp_path.iterdir()) == []
    # an existing file is kept whole
    monkeypatch.setattr(animate, "_spokes", real)
    write_gif(scene, path_old, fps=10, dpi=10, t_start=3.6)
    before = path_old.read_bytes()
    calls.clear()
    monkeypatch.setattr(animate, "_spokes", broken)
    with pytest.raises(RuntimeError):
        write_gif(scene, path_old, fps=10, dpi=10, t_start=3.4)
    assert path_old.read_bytes() == before and [p.name for p in tmp_path.iterdir()] == ["old.gif"]


def test_the_tyre_outline_is_flattened_through_the_corner():
    r, c, h = 0.07, 0.002, 0.016
    th = math.radians(120)
    x, y = (r - c) * math.cos(th), (r - c) * math.sin(th)
    pts = animate._tyre_outline(x, y, r, c, d=0.0, h=h)
    assert np.hypot(*pts.T).min() == pytest.approx(0.0, abs=1e-3 * r)      # the flat passes the corner
    assert np.hypot(pts[:, 0] - x, pts[:, 1] - y).max() == pytest.approx(r)
    assert animate.exaggeration(0.002, 0.0738) == 10


def run(*args):
    return subprocess.run([sys.executable, "-m", "pysim", *args], cwd=ROOT, capture_output=True, text=True)


@pytest.mark.parametrize("name", ["climb.png", "missing/climb.gif"])
def test_the_cli_refuses_a_bad_animation_path_before_simulating(tmp_path, name):
    target = tmp_path / name
    r = run("climb", "--step-height", "0.016", "--torque", "3.92", "--animate", str(target))
    assert r.returncode == 2
    assert len(r.stderr.strip().splitlines()) == 1 and "--animate" in r.stderr and "Traceback" not in r.stderr
    assert r.stdout == ""
    assert not target.exists() and list(tmp_path.iterdir()) == []


def test_the_cli_writes_the_animation_and_names_it_in_the_json(tmp_path, capsys, monkeypatch):
    target = tmp_path / "climb.gif"
    real = animate.write_gif
    monkeypatch.setattr(animate, "write_gif", lambda scene, path, **kw: real(scene, path, dpi=10, fps=5, **kw))
    status = cli.main(["climb", "--step-height", "0.016", "--torque", "3.92", "--json", "--animate", str(target)])
    assert status == 0
    out = json.loads(capsys.readouterr().out)
    assert out["animation"] == str(target) and out["climbed"] is True
    with Image.open(target) as im:
        assert im.n_frames > 1 and im.size == frame_size(10)


def synthetic_scene(r=0.0738, h=0.016, b=0.477, c_x=0.215, c_y=0.25) -> Scene:
    """A free-model-like front-wheel climb: rolls in from x = -0.3 m, hits the corner, bounces off
    and back, slips, climbs."""
    t = np.linspace(0.0, 2.0, 401)
    e = r - h
    th0 = math.pi - math.asin(e / r)
    s = np.clip((t - 0.6) / 1.2, 0, 1)                       # progress round the corner
    th = th0 + (math.pi / 2 - th0) * s
    c = 0.002 * np.sin(np.pi * s) * (s > 0)
    c = np.where((t > 0.9) & (t < 1.0), -0.001, c)           # off the corner for a while
    rho = r - c
    xW = np.where(t < 0.6, -0.3 + (r * math.cos(th0) + 0.3) * t / 0.6, rho * np.cos(th))
    yW = np.where(t < 0.6, e, np.maximum(rho * np.sin(th), e))
    yO = np.full_like(t, e)
    al = np.arcsin((yW - yO) / b)
    u, n = np.array([np.cos(al), np.sin(al)]), np.array([-np.sin(al), np.cos(al)])
    B = np.array([xW, yW]) - c_x * u + c_y * n
    slipping = (t > 1.1) & (t < 1.3) & (c > 0)
    phi = np.cumsum(np.r_[0.0, np.hypot(np.diff(xW), np.diff(yW))]) / r + np.where(slipping, 3 * (t - 1.1), 0)
    return Scene(t=t, xW=xW, yW=yW, phi=np.maximum.accumulate(phi), al=al, xO=xW - b * np.cos(al), yO=yO,
                 xB=B[0], yB=B[1], c=c, d=e - yW, slipping=slipping, F_N=np.where(c > 0, 6e4 * c, 0.0),
                 torque=np.full_like(t, 3.0), r=r, h=h, b=b, wheel="front", title="synthetic")


def test_a_scene_with_slip_an_approach_and_a_bounce_is_drawn(tmp_path):
    sc = synthetic_scene()
    assert animate.default_time_range(sc) == (0.0, 2.0)                     # moving from the start
    path = tmp_path / "free.gif"
    write_gif(sc, path, fps=5, dpi=10)
    with Image.open(path) as im:
        assert im.n_frames == 11


def test_the_zoom_follows_a_wheel_that_travels_and_stays_put_for_one_that_does_not():
    r = 0.07
    far = np.column_stack([np.linspace(-0.5, 0.0, 20), np.full(20, r)])
    x, y = animate._views(far - r, far + r, 1.0, 0.0)
    assert np.all(np.diff(x[:, 0]) > 0)                                     # moves with the wheel
    np.testing.assert_allclose(x[:, 1] - x[:, 0], 2 * r)
    near = np.column_stack([np.linspace(-0.05, 0.0, 20), np.full(20, r)])
    x, y = animate._views(near - r, near + r, 1.0, 0.0)
    assert np.all(x == x[0]) and np.all(y == y[0])                           # one fixed view
    assert x[0, 0] <= -0.05 - r + 1e-12 and x[0, 1] >= r - 1e-12 and (x[0, 1] - x[0, 0]) == pytest.approx(y[0, 1] - y[0, 0])
