"""pysim: wheel-ground interaction of wheeled mobile robots.

Step climbing with an elastic driven wheel (after Wilhelm et al. 2007): rigid statics, a hybrid
spring-damper tyre model built in CasADi and integrated with IDAS, torque thresholds, the same
model in Modelica (rumoca) and as FMUs.  Kinematics of wheeled mobile robots with slip and forklift
slip odometry (after Gracia & Tornero 2007).  Sweeps, report and benchmark.

The one-call API (SI units; see ``pysim.api`` and the README's "Python API")::

    >>> import pysim
    >>> res = pysim.climb(pysim.WILHELM2007, h=0.016, torque=3.92)
    >>> res.verdict, round(res.t_top, 2)
    ('climbed', 3.67)

Subpackages: ``core`` (errors, files, JSON), ``climb`` (the step-climbing model and analyses),
``wmr`` (wheeled-robot kinematics and slip odometry), ``modelica`` (rumoca backend), ``fmi``
(FMU build and run), ``studies`` (sweeps), ``app`` (command line, report, benchmark).
"""

from .core.version import __version__  # noqa: E402
from .api import (ESTIMATORS, WILHELM2007, CartParams, ClimbResult, FreeOptions, FreeResult, Geometry, Log,  # noqa: E402
                  Mobility, PathError, Robot, StaticTorque, Threshold, climb, climb_free, estimate, load_cart,
                  load_robot, min_torque, min_torque_free, mobility, read_bag, read_log, static_torque)

__all__ = ["__version__", "WILHELM2007", "CartParams", "ClimbResult", "StaticTorque", "Threshold", "Mobility",
           "Robot", "Geometry", "Log", "PathError", "ESTIMATORS", "load_cart", "static_torque", "climb",
           "min_torque", "FreeOptions", "FreeResult", "climb_free", "min_torque_free", "load_robot", "mobility", "read_log", "read_bag", "estimate"]
