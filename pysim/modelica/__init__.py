"""The Modelica toolchain: the library ``modelica/WheelGround`` compiled and simulated by rumoca."""

__all__: list[str] = []
