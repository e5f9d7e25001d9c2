"""The report's 'beyond the paper' numbers: a case without a threshold says why; the bounce flag
comes from the climbing run at the threshold."""

from pysim.climb.freesim import FreeOptions
from pysim.climb.params import WILHELM2007 as P
from pysim.studies import beyond


def test_no_threshold_has_a_reason():
    r = beyond.threshold(P, 0.016, FreeOptions(mu=0.5))
    assert r["torque"] is None and "cannot rest against the corner" in r["reason"]


def test_fast_approach_bounces_before_it_climbs():
    r = beyond.threshold(P, 0.016, FreeOptions(approach_speed=0.3))
    assert r["torque"] is not None and r["bounces"] >= 1 and r["t_top"] is not None
    slow = beyond.threshold(P, 0.016, FreeOptions(approach_speed=0.1))
    assert slow["bounces"] == 0 and slow["torque"] > r["torque"]
