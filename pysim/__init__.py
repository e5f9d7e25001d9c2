"""pysim: wheel-ground interaction of wheeled mobile robots.

Step climbing with an elastic driven wheel (Wilhelm et al. 2007): rigid statics, a hybrid
spring-damper tyre model built in CasADi and integrated with IDAS, torque thresholds.
"""

__version__ = "0.1.0"
