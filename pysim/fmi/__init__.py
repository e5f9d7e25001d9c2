"""The FMI toolchain: generic FMU build and run, each model's variable table beside its driver."""

__all__: list[str] = ["MODEL_NAMES"]

# the names of the project's FMU models (``pysim fmu build --model``), here so that the command line
# can name them without loading the models; ``models.MODELS`` holds their specs under these keys
MODEL_NAMES = ("cart", "drivecart", "forklift", "freecart", "liftoff_controller")
