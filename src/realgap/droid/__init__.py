"""DROID (thesis ch. 5): a single demonstration -> CMA-ES identified parameter distribution."""
