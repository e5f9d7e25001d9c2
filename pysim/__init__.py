"""pysim: wheel-ground interaction of wheeled mobile robots.

Step climbing with an elastic driven wheel (Wilhelm et al. 2007): rigid statics, a hybrid
spring-damper tyre model built in CasADi and integrated with IDAS, torque thresholds, the same
model in Modelica (rumoca) and as FMUs.  Kinematics of wheeled mobile robots with slip and forklift
slip odometry (Gracia & Tornero 2007): ``pysim.wmr``.  Sweeps, report and benchmark.
"""

__version__ = "0.1.0"
