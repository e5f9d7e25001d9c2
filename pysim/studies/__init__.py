"""Design studies over many simulations: sweeps (local processes or Dask)."""

__all__: list[str] = []
