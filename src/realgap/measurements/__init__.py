"""Robot measurement files (sim stand-in or real robot): schema from the task's signal groups, validation, I/O."""

from .io import read_many, read_measurements, write_measurements
from .schema import UNIT_ALIASES, MeasurementError, Measurements, known_units, validate

__all__ = ["UNIT_ALIASES", "MeasurementError", "Measurements", "known_units", "read_many", "read_measurements", "validate",
           "write_measurements"]
