"""Step climbing of a cart with an elastic driven wheel (after Wilhelm et al. 2007): parameters,
the equations, torque inputs, statics, the CasADi/IDAS simulation, the result type, the backend
contract and thresholds."""

__all__: list[str] = []
