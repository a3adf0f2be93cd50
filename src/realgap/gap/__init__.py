"""The gap loop: compare, diagnose, identify, report; the reality stand-in."""
