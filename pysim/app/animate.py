"""An animated GIF of a climb, drawn to scale from a `pysim.climb.scene.Scene`.

Three panels: the whole cart (left), a zoom on the climbing wheel and the corner (right), both
with equal axes (to scale), and the corner's normal force and the drive torque over time with a
cursor (bottom).  The step is the hatched ground: y = -h for x < 0, y = 0 for x > 0.  The climbing
wheel is drawn with its tyre flattened where it presses on the corner and on the lower ground (to
scale), with the undeformed outline dotted in the zoom; a red bar from the corner towards the wheel
centre shows the compression c, exaggerated by the factor in the legend.  Spokes turn with the
wheel's spin angle (the climbing wheel's phi; the other wheel rolls on its ground, phi = x / r), so
a wheel slipping on the corner shows spokes turning faster than the wheel moves.  The corner
contact marker is green while the tyre sticks, red (with "slipping") while it slides, hollow when
the tyre is off the corner.

Frames are the scene resampled uniformly in time (linear interpolation): ``speed`` is the playback
speed (1 real time, 0.25 four times slower).  The GIF is written atomically (a temporary file
beside the target, then renamed), so a failed run leaves no file.

    >>> from pysim.app.animate import frame_times
    >>> frame_times(0.0, 1.0, fps=10, speed=1.0, max_frames=100).size
    11
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..climb.scene import Scene, resample
from ..core.errors import InputError
from ..core.fileio import atomic_target, check_output_file

__all__ = ["FIGSIZE", "DEFAULT_MAX_FRAMES", "SPEED_RANGE", "check_gif_path", "frame_times", "default_time_range",
           "exaggeration", "frame_size", "write_gif"]

FIGSIZE = (10.0, 6.0)              # inches; the frame is FIGSIZE * dpi pixels
DEFAULT_MAX_FRAMES = 400
SPEED_RANGE = (1e-3, 1e3)          # playback speeds accepted (1 real time): beyond, a frame step over/underflows
LEAD = 0.2                         # s of scene time shown before the motion starts (default range)
_FOLLOW = 1.6                      # a view follows the motion when the union of its boxes exceeds this factor


def check_gif_path(path, what: str = "animation file") -> Path:
    """Refuse, before any work, a target that is not a writable ``.gif`` file (InputError, one line
    naming ``what``)."""
    if not str(path).lower().endswith(".gif"):
        raise InputError(f"{what} {path} must end in .gif")
    return check_output_file(path, what)


def frame_times(t0: float, t1: float, *, fps: float, speed: float, max_frames: int) -> np.ndarray:
    """Times (scene s) of the frames: uniform from t0 to t1 inclusive, one frame every
    ``speed / fps`` s of scene time (rounded so that t1 is the last frame), at most ``max_frames``
    frames (then the step is enlarged: playback is faster than ``speed``)."""
    span = float(t1) - float(t0)
    if span <= 0:
        return np.array([float(t0)])
    n = int(math.ceil(span / (speed / fps) - 1e-9)) + 1
    n = max(2, min(n, int(max_frames)))
    return np.linspace(float(t0), float(t1), n)


def default_time_range(scene: Scene) -> tuple[float, float]:
    """The scene's end, and its start skipping a resting lead-in: LEAD s before the first change of
    the positions or the torque (a standing start rests in its equilibrium until the torque rises)."""
    t = scene.t
    tol = 1e-6 * scene.r
    moved = (np.abs(scene.xW - scene.xW[0]) > tol) | (np.abs(scene.yW - scene.yW[0]) > tol) | \
            (np.abs(scene.xO - scene.xO[0]) > tol) | (np.abs(scene.phi - scene.phi[0]) > 1e-6) | \
            (np.abs(scene.torque - scene.torque[0]) > 1e-9 * max(1.0, abs(scene.torque[0])))
    if not np.any(moved):
        return float(t[0]), float(t[-1])
    k = int(np.argmax(moved))
    t_move = float(t[max(k - 1, 0)])
    return max(float(t[0]), t_move - LEAD), float(t[-1])


def exaggeration(c_max: float, r: float) -> float:
    """Factor for drawing the compression bar: 1 if c_max is at least 0.1 r (or below 1e-4 r, no
    visible compression), else the largest of 1, 2, 5, 10, 20, 50, 100 that keeps the bar within
    0.35 r."""
    if c_max <= 1e-4 * r or c_max >= 0.1 * r:
        return 1.0
    return max(f for f in (1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0) if f == 1.0 or f * c_max <= 0.35 * r)


def frame_size(dpi: float) -> tuple[int, int]:
    """(width, height) in pixels of a frame written at ``dpi``."""
    return int(round(FIGSIZE[0] * dpi)), int(round(FIGSIZE[1] * dpi))


# --- geometry of the drawing -----------------------------------------------------------------
_CIRCLE = np.linspace(0.0, 2.0 * np.pi, 181)


def _tyre_outline(x: float, y: float, r: float, c: float, d: float, h: float) -> np.ndarray:
    """The climbing tyre's outline (181, 2): a circle of radius r round (x, y), flattened to the
    chord through the corner where it overlaps the corner (c > 0) and to y = -h where it
    penetrates the lower ground (d > 0)."""
    pts = np.column_stack([x + r * np.cos(_CIRCLE), y + r * np.sin(_CIRCLE)])
    rho = math.hypot(x, y)
    if c > 0 and rho > 0:
        v = np.array([-x, -y]) / rho                  # unit vector wheel centre -> corner
        reach = (pts - [x, y]) @ v
        over = reach > rho
        pts[over] -= np.outer(reach[over] - rho, v)
    if d > 0:
        pts[:, 1] = np.maximum(pts[:, 1], -h)
    return pts


def _spokes(x: float, y: float, r: float, phi: float, count: int = 4):
    """Spoke segments (NaN-separated) of a wheel turned by phi (clockwise positive; at phi = 0 the
    first spoke points up), and the first spoke alone."""
    a = np.pi / 2 - phi + 2 * np.pi * np.arange(count) / count
    ends = np.column_stack([x + 0.62 * r * np.cos(a), y + 0.62 * r * np.sin(a)])
    seg = np.full((3 * count, 2), np.nan)
    seg[0::3] = [x, y]
    seg[1::3] = ends
    return seg, np.array([[x, y], ends[0]])


def _matched(lo: np.ndarray, hi: np.ndarray, ratio: float) -> tuple[np.ndarray, np.ndarray]:
    """Limits round the box [lo, hi] widened so that height / width equals ``ratio`` (equal axes)."""
    centre, size = (lo + hi) / 2, (hi - lo)
    w, hgt = size[..., 0], size[..., 1]
    w, hgt = np.maximum(w, hgt / ratio), np.maximum(hgt, w * ratio)
    half = np.stack([w, hgt], axis=-1) / 2
    return centre - half, centre + half


def _views(lo: np.ndarray, hi: np.ndarray, ratio: float, pad: float):
    """Per-frame (xlim, ylim) of a panel showing the boxes [lo_k, hi_k] (n, 2): one fixed view if
    the union of the boxes is not much larger than the largest box, else a window of the largest
    box's size following each box's centre."""
    lo, hi = lo - pad, hi + pad
    u_lo, u_hi = lo.min(axis=0), hi.max(axis=0)
    box = (hi - lo).max(axis=0)
    if np.all(u_hi - u_lo <= _FOLLOW * box):
        a, b = _matched(u_lo, u_hi, ratio)
        return np.tile([a[0], b[0]], (lo.shape[0], 1)), np.tile([a[1], b[1]], (lo.shape[0], 1))
    centre = (lo + hi) / 2
    a, b = _matched(centre - box / 2, centre + box / 2, ratio)
    return np.column_stack([a[:, 0], b[:, 0]]), np.column_stack([a[:, 1], b[:, 1]])


def _axes_ratio(fig, ax) -> float:
    pos = ax.get_position()
    return (pos.height * fig.get_figheight()) / (pos.width * fig.get_figwidth())


# --- the GIF ------------------------------------------------------------------------------------
def write_gif(scene: Scene, path, *, fps: float = 25, speed: float = 1.0, max_frames: int = DEFAULT_MAX_FRAMES,
              dpi: float = 80, t_start: float | None = None, t_end: float | None = None,
              exaggerate: float | None = None) -> Path:
    """Write the scene as an animated GIF at ``path`` (must end in .gif) and return the path.

    ``fps`` frames per second of playback; ``speed`` playback speed (1 real time, 0.25 slow
    motion); at most ``max_frames`` frames (a longer scene plays faster, the label says how fast);
    ``dpi`` sets the frame size (FIGSIZE * dpi pixels); ``t_start``, ``t_end`` the scene times shown
    (default `default_time_range`); ``exaggerate`` the drawing factor of the compression bar
    (default `exaggeration`).  The file is written to a temporary file beside it and renamed."""
    check_gif_path(path)
    for name, value in (("fps", fps), ("speed", speed), ("dpi", dpi)):
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
            raise InputError(f"write_gif: {name} must be a finite number > 0, got {value!r}")
    if not SPEED_RANGE[0] <= speed <= SPEED_RANGE[1]:
        raise InputError(f"write_gif: speed must be between {SPEED_RANGE[0]:g} and {SPEED_RANGE[1]:g}, got {speed!r}")
    if isinstance(max_frames, bool) or not isinstance(max_frames, int) or max_frames < 2:
        raise InputError(f"write_gif: max_frames must be an integer >= 2, got {max_frames!r}")
    d0, d1 = default_time_range(scene)
    t0 = d0 if t_start is None else float(t_start)
    t1 = d1 if t_end is None else float(t_end)
    if not (scene.t[0] - 1e-12 <= t0 <= t1 <= scene.t[-1] + 1e-12):
        raise InputError(f"write_gif: time range [{t0:g}, {t1:g}] s is not within the scene's "
                         f"[{scene.t[0]:g}, {scene.t[-1]:g}] s")
    times = frame_times(t0, t1, fps=fps, speed=speed, max_frames=max_frames)
    frames = resample(scene, times)
    c_max = float(np.max(frames.c)) if frames.n else 0.0
    factor = float(exaggerate) if exaggerate is not None else exaggeration(c_max, scene.r)
    if not math.isfinite(factor) or factor <= 0:
        raise InputError(f"write_gif: exaggerate must be a finite number > 0, got {exaggerate!r}")
    eff_speed = speed if times.size < 2 else (t1 - t0) / ((times.size - 1) / fps)

    from matplotlib.animation import PillowWriter
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, Polygon
    from matplotlib.ticker import MaxNLocator
    from PIL import Image

    class _Writer(PillowWriter):
        """PillowWriter keeping each frame as a palette image (a quarter of the memory of RGB)."""

        def grab_frame(self, **savefig_kwargs):
            super().grab_frame(**savefig_kwargs)
            im = self._frames[-1]
            if im.mode == "RGB":
                self._frames[-1] = im.quantize(colors=255, method=Image.Quantize.FASTOCTREE)

    fig = Figure(figsize=FIGSIZE, dpi=dpi, facecolor="white")
    FigureCanvasAgg(fig)
    gs = fig.add_gridspec(2, 2, width_ratios=[1.45, 1.0], height_ratios=[3.3, 1.0], left=0.06, right=0.93,
                          bottom=0.08, top=0.9, wspace=0.12, hspace=0.28)
    ax_cart, ax_zoom, ax_t = fig.add_subplot(gs[0, 0]), fig.add_subplot(gs[0, 1]), fig.add_subplot(gs[1, :])
    fig.suptitle(scene.title or "step climb", fontsize=11)
    ax_cart.set_title("whole cart (to scale, m)", fontsize=9)
    ax_zoom.set_title(f"{scene.wheel} wheel at the corner (to scale, m)", fontsize=9)
    r, h = scene.r, scene.h
    n = frames.n

    # views: the whole cart, and the climbing wheel with the corner
    pts_x = np.column_stack([frames.xW - r, frames.xW + r, frames.xO - r, frames.xO + r, frames.xB])
    pts_y = np.column_stack([frames.yW - r, frames.yW + r, frames.yO - r, frames.yO + r, frames.yB])
    cart_lo = np.column_stack([np.minimum(pts_x.min(axis=1), 0.0), np.minimum(pts_y.min(axis=1), -h)])
    cart_hi = np.column_stack([np.maximum(pts_x.max(axis=1), 0.0), pts_y.max(axis=1)])
    cart_hi[:, 1] += 0.35 * (cart_hi[:, 1] - cart_lo[:, 1])         # headroom for the text and the legend
    cart_x, cart_y = _views(cart_lo, cart_hi, _axes_ratio(fig, ax_cart), 0.12 * r)
    W = np.column_stack([frames.xW, frames.yW])
    zoom_x, zoom_y = _views(W - 1.15 * r, W + 1.15 * r, _axes_ratio(fig, ax_zoom), 0.05 * r)

    # the ground, hatched, wide enough for every view
    x_a = min(cart_x.min(), zoom_x.min()) - r
    x_b = max(cart_x.max(), zoom_x.max()) + r
    y_a = min(cart_y.min(), zoom_y.min()) - r
    ground = [(x_a, -h), (0.0, -h), (0.0, 0.0), (x_b, 0.0), (x_b, y_a), (x_a, y_a)]
    art = {}
    for key, ax in (("cart", ax_cart), ("zoom", ax_zoom)):
        ax.set_aspect("equal", adjustable="datalim")
        ax.add_patch(Polygon(ground, closed=True, facecolor="0.88", edgecolor="0.35", hatch="////", lw=1.0,
                             zorder=1))
        ax.tick_params(labelsize=7)
        ax.xaxis.set_major_locator(MaxNLocator(5))
        ax.yaxis.set_major_locator(MaxNLocator(5))
        a = {}
        a["body"] = ax.add_patch(Polygon(np.zeros((3, 2)), closed=True, facecolor="tab:blue", alpha=0.25,
                                         edgecolor="tab:blue", lw=1.2, zorder=2))
        a["axle"], = ax.plot([], [], color="tab:blue", lw=2.0, zorder=3)
        a["tyre"] = ax.add_patch(Polygon(np.zeros((3, 2)), closed=True, facecolor="0.97", edgecolor="0.1",
                                         lw=1.6, zorder=4))
        a["other"] = ax.add_patch(Circle((0, 0), r, facecolor="0.97", edgecolor="0.1", lw=1.6, zorder=4))
        for w in ("c", "o"):
            a[f"rim_{w}"] = ax.add_patch(Circle((0, 0), 0.62 * r, fill=False, edgecolor="0.55", lw=0.8, zorder=5))
            a[f"spokes_{w}"], = ax.plot([], [], color="0.45", lw=0.9, zorder=5)
            a[f"spoke1_{w}"], = ax.plot([], [], color="tab:orange", lw=2.2, solid_capstyle="round", zorder=6)
        a["cm"], = ax.plot([], [], "o", ms=8, mfc="white", mec="black", mew=1.5, zorder=8)
        a["cm+"], = ax.plot([], [], "+", ms=8, color="black", mew=1.2, zorder=9)
        a["contact"], = ax.plot([0.0], [0.0], "o", ms=6 if key == "cart" else 8, mec="black", zorder=10)
        art[key] = a
    z = art["zoom"]
    z["ghost"] = ax_zoom.add_patch(Circle((0, 0), r, fill=False, edgecolor="0.3", lw=0.8, ls=":", zorder=5))
    z["bar"], = ax_zoom.plot([], [], color="red", lw=3.0, solid_capstyle="butt", zorder=7)
    z["state"] = ax_zoom.text(0.97, 0.96, "", transform=ax_zoom.transAxes, ha="right", va="top", fontsize=11,
                              fontweight="bold", color="red", zorder=11)
    handles = [Line2D([], [], marker="o", ls="", ms=7, mfc="white", mec="black", label="centre of mass"),
               Line2D([], [], color="tab:orange", lw=2.2, label="spoke (turns with phi)"),
               Line2D([], [], color="red", lw=3, label=f"tyre compression c (x{factor:g})"),
               Line2D([], [], color="0.3", lw=0.8, ls=":", label="undeformed tyre (zoom)"),
               Line2D([], [], marker="o", ls="", mfc="tab:green", mec="black", label="corner contact: sticks"),
               Line2D([], [], marker="o", ls="", mfc="red", mec="red", label="corner contact: slips")]
    ax_cart.legend(handles=handles, loc="upper right", fontsize=7, framealpha=0.9).set_zorder(12)
    info = ax_cart.text(0.02, 0.97, "", transform=ax_cart.transAxes, ha="left", va="top", family="monospace",
                        fontsize=8.5, zorder=11, bbox=dict(boxstyle="round", facecolor="white", alpha=0.85))

    # F_N and torque over time, with a cursor
    sel = (scene.t >= t0) & (scene.t <= t1)
    ts = np.concatenate([[t0], scene.t[sel], [t1]])
    first, last = resample(scene, [t0]), resample(scene, [t1])
    FN = np.concatenate([first.F_N, scene.F_N[sel], last.F_N])
    TQ = np.concatenate([first.torque, scene.torque[sel], last.torque])
    ax_t.plot(ts, FN, color="tab:red", lw=1.2)
    ax_t.set_ylabel("F_N (N)", color="tab:red", fontsize=8)
    ax_t.set_xlabel("t (s)", fontsize=8)
    ax_t.tick_params(labelsize=7)
    ax_q = ax_t.twinx()
    ax_q.plot(ts, TQ, color="tab:blue", lw=1.2)
    ax_q.set_ylabel("torque (N m)", color="tab:blue", fontsize=8)
    ax_q.tick_params(labelsize=7)
    ax_t.set_xlim(t0, t1 if t1 > t0 else t0 + 1e-3)
    cursor = ax_t.axvline(t0, color="black", lw=1.0)
    fn_dot, = ax_t.plot([], [], "o", color="tab:red", ms=4)

    dt = (t1 - t0) / max(n - 1, 1)
    decimals = int(min(6, max(2, math.ceil(-math.log10(dt)) + 1))) if dt > 0 else 3
    shown = speed if abs(eff_speed / speed - 1.0) < 0.02 else eff_speed      # rounding to whole frames
    speed_text = "real time" if abs(shown - 1.0) < 1e-9 else f"x{shown:.3g} speed"
    phi_o = (frames.xO - frames.xO[0]) / r            # the other wheel rolls on its ground

    def draw(k: int):
        xw, yw, c, d = frames.xW[k], frames.yW[k], frames.c[k], frames.d[k]
        touching, slipping = c > 0, bool(frames.slipping[k]) and c > 0
        tyre = _tyre_outline(xw, yw, r, c, d, h)
        body = [(xw, yw), (frames.xB[k], frames.yB[k]), (frames.xO[k], frames.yO[k])]
        for key, ax in (("cart", ax_cart), ("zoom", ax_zoom)):
            a = art[key]
            a["body"].set_xy(body)
            a["axle"].set_data([xw, frames.xO[k]], [yw, frames.yO[k]])
            a["tyre"].set_xy(tyre)
            a["other"].center = (frames.xO[k], frames.yO[k])
            for w, (x, y, ph) in (("c", (xw, yw, frames.phi[k])), ("o", (frames.xO[k], frames.yO[k], phi_o[k]))):
                a[f"rim_{w}"].center = (x, y)
                seg, first_spoke = _spokes(x, y, r, ph)
                a[f"spokes_{w}"].set_data(seg[:, 0], seg[:, 1])
                a[f"spoke1_{w}"].set_data(first_spoke[:, 0], first_spoke[:, 1])
            a["cm"].set_data([frames.xB[k]], [frames.yB[k]])
            a["cm+"].set_data([frames.xB[k]], [frames.yB[k]])
            a["contact"].set_markerfacecolor("red" if slipping else ("tab:green" if touching else "none"))
            a["contact"].set_markeredgecolor("red" if slipping else "black")
            ax.set_xlim(*(cart_x[k] if key == "cart" else zoom_x[k]))
            ax.set_ylim(*(cart_y[k] if key == "cart" else zoom_y[k]))
        z["ghost"].center = (xw, yw)
        rho = math.hypot(xw, yw)
        if touching and rho > 0:
            L = min(factor * c, rho)
            z["bar"].set_data([0.0, L * xw / rho], [0.0, L * yw / rho])
        else:
            z["bar"].set_data([], [])
        z["state"].set_text("slipping" if slipping else ("" if touching else "off the corner"))
        z["state"].set_color("red" if slipping else "0.3")
        info.set_text(f"t   = {frames.t[k]:.{decimals}f} s ({speed_text})\n"
                      f"T   = {frames.torque[k]:.3f} N m\n"
                      f"F_N = {frames.F_N[k]:.1f} N\n"
                      f"c   = {c * 1e3:.2f} mm\n"
                      f"al  = {math.degrees(frames.al[k]):.2f} deg")
        cursor.set_xdata([frames.t[k], frames.t[k]])
        fn_dot.set_data([frames.t[k]], [frames.F_N[k]])

    path = Path(path)
    with atomic_target(path, ".gif") as tmp:
        writer = _Writer(fps=fps)
        with writer.saving(fig, tmp, dpi):
            for k in range(n):
                draw(k)
                writer.grab_frame()
    return path
