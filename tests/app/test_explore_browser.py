"""``pysim explore`` in a real headless Chromium (Debian's chromium and chromium-driver, driven by
selenium), against a server started from the wheel installed in a fresh environment, in a folder
outside the repository, on a free loopback port, and always stopped at the end.

The numbers checked are the paper's (Wilhelm et al. 2007, Table II, simulated step thresholds:
3.91 N m at 16 mm, on which k_v is calibrated, and 2.62 N m at 8.42 mm, a prediction), read from
the page as the user sees them.  Skips, with the reason, only where no Chromium or driver is found
(tools/system-packages.sh installs them).
"""

from __future__ import annotations

import json
import shutil
import subprocess
import threading
import time
import urllib.error
import urllib.request
from io import BytesIO

import pytest

from conftest import clean_env

pytestmark = pytest.mark.slow      # a headless chromium drives the explorer page

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
DRIVER = shutil.which("chromedriver")
if CHROMIUM is None or DRIVER is None:
    reason = "no Chromium found (chromium and chromium-driver: tools/system-packages.sh installs them)"
    print(f"\ntests/app/test_explore_browser.py skipped: {reason}")
    pytest.skip(reason, allow_module_level=True)

from selenium import webdriver                                   # noqa: E402 (pinned: must import)
from selenium.webdriver.chrome.service import Service            # noqa: E402
from selenium.webdriver.common.action_chains import ActionChains  # noqa: E402
from selenium.webdriver.common.by import By                      # noqa: E402
from selenium.webdriver.common.keys import Keys                  # noqa: E402
from selenium.webdriver.support.ui import WebDriverWait          # noqa: E402

WAIT = 90          # s for the page to show an answer (a timeout is a failure, not a measured time)


@pytest.fixture(scope="module")
def server(installed_python, tmp_path_factory):
    """The URL of `pysim explore --port 0` run from the installed wheel in an empty folder; the
    process is stopped (terminate, then kill) whatever the tests did."""
    cwd = tmp_path_factory.mktemp("outside")
    proc = subprocess.Popen([str(installed_python), "-m", "pysim", "explore", "--port", "0"], cwd=cwd,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=clean_env())
    err: list[str] = []
    threading.Thread(target=lambda: err.extend(proc.stderr), daemon=True).start()
    try:
        line = ""
        deadline = time.monotonic() + 300           # the first start compiles the native engines
        while "serving on" not in line and time.monotonic() < deadline and proc.poll() is None:
            line = proc.stdout.readline()
        assert "serving on" in line, f"the server did not start: {line!r} {''.join(err)[-2000:]}"
        url = line.split("serving on ", 1)[1].split()[0]
        assert url.startswith("http://127.0.0.1:")
        yield {"url": url, "stderr": err, "cwd": cwd}
    finally:
        proc.terminate()
        try:
            proc.wait(15)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(15)
    assert "Traceback" not in "".join(err), "".join(err)[-3000:]


@pytest.fixture(scope="module")
def downloads(tmp_path_factory):
    return tmp_path_factory.mktemp("downloads")


@pytest.fixture(scope="module")
def browser(downloads):
    opts = webdriver.ChromeOptions()
    opts.add_experimental_option("prefs", {"download.default_directory": str(downloads),
                                           "download.prompt_for_download": False})
    # a headless window counts as hidden: without these Chromium may throttle requestAnimationFrame,
    # and the page's animation (driven by it) would stand still in the test alone
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1400,1300",
              "--disable-background-timer-throttling", "--disable-renderer-backgrounding",
              "--disable-backgrounding-occluded-windows"):
        opts.add_argument(a)
    opts.binary_location = CHROMIUM
    drv = webdriver.Chrome(service=Service(DRIVER), options=opts)
    try:
        yield drv
    finally:
        drv.quit()


def text_of(drv, id_: str) -> str:
    return drv.find_element(By.ID, id_).text


def wait_text(drv, id_: str, want: str) -> str:
    WebDriverWait(drv, WAIT).until(lambda d: text_of(d, id_) == want,
                                   message=f"#{id_} never showed {want!r}")
    return text_of(drv, id_)


def box(drv, key: str):
    return drv.find_element(By.NAME, key)


def open_page(drv, url: str, step: str = "3.91 N m"):
    drv.get(url)
    wait_text(drv, "ans-step", step)


# The page tests run in this order on one browser (each page load costs a Dash start-up): the
# default page, its animation, the drag, the shared link (a fresh page), a bad value, screenshots.
def test_default_page_shows_the_16_mm_threshold_served_offline(server, browser):
    open_page(browser, server["url"])
    assert text_of(browser, "ans-step") == "3.91 N m"
    WebDriverWait(browser, WAIT).until(lambda d: "N m" in text_of(d, "ans-static"))
    assert box(browser, "h_mm").get_attribute("value") == "16"
    assert "bracket" in text_of(browser, "ans-step-note") and "simulations" in text_of(browser, "ans-step-note")
    WebDriverWait(browser, WAIT).until(lambda d: text_of(d, "ans-verdict") in ("climbed", "failed"))
    # every script, style and font came from this server (nothing from the internet)
    urls = browser.execute_script("return performance.getEntriesByType('resource').map(e => e.name)")
    assert urls and all(u.startswith(server["url"]) for u in urls), [u for u in urls if not u.startswith(server["url"])]


def test_the_animation_plays(server, browser):
    if "ans-step" not in browser.page_source:
        open_page(browser, server["url"])
    WebDriverWait(browser, WAIT).until(
        lambda d: int(d.execute_script("return Number(document.getElementById('scene').dataset.frames || 0)")) > 10)
    seen_frames, seen_pixels = set(), set()
    # sample until three frames were seen (the page may restart the animation while its first
    # answers still arrive), at most WAIT seconds
    deadline = time.monotonic() + WAIT
    while (len(seen_frames) < 3 or len(seen_pixels) < 3) and time.monotonic() < deadline:
        seen_frames.add(browser.execute_script("return document.getElementById('scene').dataset.frame"))
        seen_pixels.add(browser.execute_script("return document.getElementById('scene').toDataURL().length + ':' + "
                                               "document.getElementById('scene').toDataURL().slice(-200)"))
        time.sleep(0.2)
    assert len(seen_frames) >= 3, seen_frames
    assert len(seen_pixels) >= 3                                   # the drawing itself changes


def _drag_to(drv, key: str, target: float, step: float):
    """Drag the slider's thumb towards ``target`` with the mouse (a second drag corrects the first by
    the value per pixel it showed), then finish with the keys (a page key moves 10 steps, an arrow
    one), as a user aiming for a value does."""
    wrap = drv.find_element(By.ID, f"slw-{key}")
    track = wrap.find_element(By.CSS_SELECTOR, ".dash-slider-track")
    thumb = wrap.find_element(By.CSS_SELECTOR, "[role=slider]")
    lo, hi = float(thumb.get_attribute("aria-valuemin")), float(thumb.get_attribute("aria-valuemax"))
    per_px = (hi - lo) / track.size["width"]
    for _ in range(3):
        now = float(thumb.get_attribute("aria-valuenow"))
        px = int(round((target - now) / per_px))
        if abs(target - now) < 10 * step or px == 0:
            break
        ActionChains(drv).click_and_hold(thumb).move_by_offset(px, 0).release().perform()
        moved = float(thumb.get_attribute("aria-valuenow")) - now
        if moved and (target - now) * moved > 0:
            per_px = abs(moved / px)
    for _ in range(5):                     # the keys of one correction typed in one go
        now = float(thumb.get_attribute("aria-valuenow"))
        diff = round((target - now) / step)
        if diff == 0:
            break
        page, arrow = divmod(abs(diff), 10)
        up = diff > 0
        thumb.send_keys((Keys.PAGE_UP if up else Keys.PAGE_DOWN) * page + (Keys.ARROW_RIGHT if up else Keys.ARROW_LEFT) * arrow)
    return float(thumb.get_attribute("aria-valuenow"))


def test_dragging_the_step_height_to_8_42_mm_shows_2_62(server, browser):
    if text_of(browser, "ans-step") != "3.91 N m":
        open_page(browser, server["url"])
    assert _drag_to(browser, "h_mm", 8.42, 0.01) == pytest.approx(8.42)
    assert wait_text(browser, "ans-step", "2.62 N m") == "2.62 N m"
    assert box(browser, "h_mm").get_attribute("value") == "8.42"
    WebDriverWait(browser, WAIT).until(lambda d: "h_mm=8.42" in d.current_url)


def test_a_shared_url_reproduces_the_numbers(server, browser):
    if text_of(browser, "ans-step") != "2.62 N m":
        open_page(browser, server["url"] + "?h_mm=8.42", "2.62 N m")
    box(browser, "torque").send_keys(Keys.BACKSPACE, "3")        # run torque 4 -> 3 N m
    WebDriverWait(browser, WAIT).until(lambda d: "torque=3&" in d.current_url)
    WebDriverWait(browser, WAIT).until(lambda d: text_of(d, "ans-verdict") in ("climbed", "failed")
                                       and "N m" in text_of(d, "ans-ramp"))
    shared, shown = browser.current_url, {i: text_of(browser, f"ans-{i}") for i in ("static", "step", "ramp", "verdict")}
    browser.get("about:blank")
    open_page(browser, shared, "2.62 N m")                        # a fresh page from the link alone
    for key, value in shown.items():
        assert wait_text(browser, f"ans-{key}", value) == value
    assert box(browser, "h_mm").get_attribute("value") == "8.42"
    assert box(browser, "torque").get_attribute("value") == "3"


def test_a_bad_value_shows_the_field_message(server, browser):
    if "N m" not in text_of(browser, "ans-step"):
        open_page(browser, server["url"])
    good = text_of(browser, "ans-step")
    m = box(browser, "m")
    m.send_keys(Keys.END, "x")                                     # 20.64x
    WebDriverWait(browser, WAIT).until(lambda d: "not a number" in d.find_element(By.ID, "field-m").text)
    assert "'20.64x' is not a number" in browser.find_element(By.ID, "field-m").text
    wait_text(browser, "ans-step", "—")
    m.send_keys(Keys.BACKSPACE)
    wait_text(browser, "ans-step", good)
    assert browser.find_element(By.ID, "field-m").text.strip() == "m [kg]"
    b = box(browser, "b")
    b.send_keys(Keys.BACKSPACE * 5 + "0.05")                                            # below the wheel radius
    WebDriverWait(browser, WAIT).until(lambda d: "must exceed the wheel radius" in d.find_element(By.ID, "field-b").text)
    assert "wheelbase b = 0.05 m" in browser.find_element(By.ID, "field-b").text


def _check_png(png: bytes, path):
    """A screenshot of the page: full size, and not blank (many colours, a real spread of grey levels)."""
    from PIL import Image, ImageStat
    path.write_bytes(png)
    img = Image.open(BytesIO(png)).convert("RGB")
    assert img.size[0] >= 1200 and img.size[1] >= 1000, img.size
    colours = img.getcolors(maxcolors=1 << 20)
    assert colours is not None and len(colours) > 200, "nearly blank screenshot"
    stat = ImageStat.Stat(img.convert("L"))
    assert stat.stddev[0] > 20, f"nearly uniform screenshot (grey-level spread {stat.stddev[0]:.1f})"


def test_screenshots_of_the_main_states(server, browser, tmp_path):
    if "must exceed" not in browser.page_source:
        open_page(browser, server["url"] + "?b=0.05", "—")
    _check_png(browser.get_screenshot_as_png(), tmp_path / "bad_value.png")
    b = box(browser, "b")
    b.send_keys(Keys.BACKSPACE * 4 + "0.477")
    WebDriverWait(browser, WAIT).until(lambda d: "N m" in text_of(d, "ans-step"))
    WebDriverWait(browser, WAIT).until(lambda d: d.find_elements(By.CSS_SELECTOR, "#g-fig7 .scatterlayer .trace"))
    _check_png(browser.get_screenshot_as_png(), tmp_path / "design.png")
    from PIL import Image
    img = Image.open(BytesIO(browser.find_element(By.ID, "scene").screenshot_as_png)).convert("RGB")
    assert len(img.getcolors(maxcolors=1 << 20) or range(10 ** 6)) > 20     # the cart is drawn


def test_a_robot_file_loads_and_the_design_saves(server, browser, downloads, tmp_path):
    if "N m" not in text_of(browser, "ans-step"):
        open_page(browser, server["url"])
    robot = tmp_path / "heavier.toml"
    robot.write_text('[step_climbing]\npreset = "wilhelm2007"\nm = 25.5\nc_x = 0.3\n')
    browser.find_element(By.CSS_SELECTOR, "#upload input[type=file]").send_keys(str(robot))
    WebDriverWait(browser, WAIT).until(lambda d: box(d, "m").get_attribute("value") == "25.5")
    assert box(browser, "c_x").get_attribute("value") == "0.3"
    assert "loaded heavier.toml" in text_of(browser, "msg-file")
    WebDriverWait(browser, WAIT).until(lambda d: "m=25.5" in d.current_url)
    for button, name in (("save-toml", "explorer_design.toml"), ("save-csv", "explorer_run.csv")):
        browser.find_element(By.ID, button).click()
        WebDriverWait(browser, WAIT).until(lambda d: (downloads / name).exists() and (downloads / name).stat().st_size > 0)
    from pysim.climb.params import load_toml
    saved = load_toml(downloads / "explorer_design.toml")        # the loader of --robot
    assert saved.m == 25.5 and saved.c_x == 0.3
    header = (downloads / "explorer_run.csv").read_text().splitlines()[0]
    assert header.startswith("t [s],th [rad],al [rad],c [m]")


def test_twenty_concurrent_clients(server):
    """20 clients at once, each loading the page and asking for a different design (bounded: one
    round each, every request with a timeout); no error, and the 16 mm answer is the paper's."""
    url = server["url"]
    heights = [round(5.5 + 1.0 * i, 2) for i in range(19)] + [16.0]
    results, errors = {}, []

    def client(h):
        try:
            for path in ("", "_dash-layout", "_dash-dependencies", "assets/explore.js"):
                with urllib.request.urlopen(url + path, timeout=120) as r:
                    assert r.status == 200
            with urllib.request.urlopen(f"{url}api/answers?h_mm={h}", timeout=120) as r:
                results[h] = json.loads(r.read())
        except Exception as exc:                                   # collected and reported below
            errors.append(f"h = {h} mm: {exc!r}")

    threads = [threading.Thread(target=client, args=(h,)) for h in heights]
    for t in threads:
        t.start()
    for t in threads:
        t.join(180)
    assert not errors, errors
    assert len(results) == 20
    for h, a in results.items():
        assert a["static"]["status"] == "ok"
        assert a["step"]["status"] in ("ok", "undecided", "outside the model's domain", "no threshold"), a
    assert round(results[16.0]["step"]["torque"], 2) == 3.91
    # a bad value over the API: a 400 naming the rule, not a server error
    with pytest.raises(urllib.error.HTTPError) as info:
        urllib.request.urlopen(f"{url}api/answers?h_mm=abc", timeout=60)
    assert info.value.code == 400
    assert "is not a number" in info.value.read().decode()
