"""The native climb engine: one compiled call per simulation (``fmu/src/native.c``) on the FMUs'
model layer, generated equations and Dormand-Prince event engine, driven through ctypes.

``build`` compiles the shared library on first use (fingerprinted, into the FMU build folder);
``engine`` is the ``native`` backend's ``simulate``.
"""

__all__: list[str] = []
