"""Kinematics of wheeled mobile robots with any set of fixed, orientable, castor and Swedish
wheels, with and without slip (Gracia & Tornero 2007, Secs. 2-3).

* ``wheels``: the wheel models and their two-row equations (eqs. 1-3);
* ``robot``: robot descriptions in TOML;
* ``kinematics``: the compound matrix A (eqs. 6-7), mobility, assignability, forward / inverse /
  mixed solutions and singular configurations (eqs. 8-14);
* ``traction``: traction laws and slip ratio / slip angle (eqs. 38-39, 53);
* ``slip``: least-squares and weighted least-squares slip models (eqs. 15, 54-56), the quasi-static
  slip model (eqs. 45-52) and the dissipation-functional counterexample (eqs. 19-23).

Conventions (``docs/model.md``): the robot frame R has x_R and y_R in the floor plane (for the
paper's tricycle: origin mid-axle, x_R towards wheel 1, y_R forward); angles are counter-clockwise;
a wheel's slip velocity is resolved in its frame (x along the wheel axle, y along the wheel plane)
and a positive wheel rate moves the contact point along +y, so a wheel rolling forwards turns
with a negative rate.
"""

__all__ = []
