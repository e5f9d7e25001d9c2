"""The Python API: the README's examples run as doctests, every public name has a docstring,
every module declares ``__all__``, and the results are typed."""

from __future__ import annotations

import doctest
import importlib
import inspect
import pkgutil
import re

import numpy as np
import pytest

from conftest import ROOT

import pysim


def _readme_examples() -> list[str]:
    text = (ROOT / "README.md").read_text()
    section = text[text.index("## Python API"):text.index("## Command line")]
    return re.findall(r"```python\n(.*?)```", section, re.S)


def test_the_readme_python_api_examples_run_as_doctests(monkeypatch):
    blocks = _readme_examples()
    assert len(blocks) == 3
    monkeypatch.chdir(ROOT)
    parser, runner = doctest.DocTestParser(), doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
    for i, block in enumerate(blocks):
        test = parser.get_doctest(block, {}, f"README Python API block {i + 1}", "README.md", 0)
        assert len(test.examples) == 3
        runner.run(test)
    assert runner.failures == 0


@pytest.mark.parametrize("module", ["pysim", "pysim.api", "pysim.backends"])
def test_module_docstring_examples(module):
    res = doctest.testmod(importlib.import_module(module), optionflags=doctest.ELLIPSIS)
    assert res.failed == 0 and res.attempted > 0


def _modules():
    for info in pkgutil.walk_packages(pysim.__path__, "pysim."):
        if info.name != "pysim.__main__":
            yield importlib.import_module(info.name)


def test_every_module_declares_all_and_documents_its_public_functions():
    missing_all, undocumented = [], []
    for mod in [pysim, *_modules()]:
        if not hasattr(mod, "__all__"):
            missing_all.append(mod.__name__)
            continue
        for name in mod.__all__:
            obj = getattr(mod, name)
            if (inspect.isfunction(obj) or inspect.isclass(obj)) and obj.__module__ == mod.__name__ \
                    and not (obj.__doc__ or "").strip():
                undocumented.append(f"{mod.__name__}.{name}")
    assert not missing_all, missing_all
    assert not undocumented, undocumented


def test_the_api_results_are_typed(cart):
    s = pysim.static_torque(cart, 0.016)
    assert isinstance(s, pysim.StaticTorque) and s.torque == pytest.approx(4.6554, abs=1e-4)
    t = pysim.min_torque(cart, 0.016)
    assert isinstance(t, pysim.Threshold) and t.bracket[0] < t.torque == t.bracket[1]
    assert t.bracket[1] - t.bracket[0] <= t.tol and t.backend == "native"        # the threshold default
    res = pysim.climb(cart, 0.016, t.torque)
    assert isinstance(res, pysim.ClimbResult) and res.verdict == "climbed"
    for name in ("t", "x", "contact", "work_in", "dissipated"):
        assert getattr(res, name) is not None and len(getattr(res, name).shape) >= 1
    assert pysim.load_cart(ROOT / "examples" / "robots" / "step_climbing_cart.toml").m > 0


def test_the_api_estimates_a_path_from_a_log(tmp_path):
    from pysim.wmr import forklift as F, logs
    fk = F.load()
    run = F.simulate(fk, F.SCENARIOS["ideal"], F.Experiment("rectangle", 0.5, 1.0, 0))
    path = tmp_path / "log.csv"
    logs.write(path, logs.from_array(run["log"]))
    log = pysim.read_log(path)
    est = pysim.estimate(log, "dm", net_rotation=run["net_rotation"])
    assert isinstance(est, pysim.PathError) and est.J_true < 0.01
    from pysim.core.errors import InputError
    with pytest.raises(InputError, match="unknown estimator"):
        pysim.estimate(log, "nonsense")
    from pysim.wmr import rosbag
    rosbag.write_sensor_bag(tmp_path / "bag", log)
    from_bag = pysim.read_bag(tmp_path / "bag")
    assert np.allclose(from_bag.phi1, log.phi1) and np.allclose(from_bag.truth, log.truth)
    assert pysim.estimate(from_bag, "dm", net_rotation=run["net_rotation"]).J_true == pytest.approx(est.J_true, abs=1e-9)
