"""Robot measurement files (sim stand-in or real robot): schema, validation, I/O."""

from .io import read_measurements, write_measurements
from .schema import TASKS, UNIT_ALIASES, UNITS, MeasurementError, Measurements, validate

__all__ = ["TASKS", "UNITS", "UNIT_ALIASES", "MeasurementError", "Measurements",
           "read_measurements", "validate", "write_measurements"]
