"""The FMI toolchain: generic FMU build and run, each model's variable table beside its driver."""

__all__: list[str] = []
