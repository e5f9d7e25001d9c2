"""Shared foundations that import nothing else of pysim: errors, file I/O, JSON, JIT options,
resource paths and the version."""

__all__: list[str] = []
