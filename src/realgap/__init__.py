"""realgap: close the reality gap between MuJoCo models and robot measurements."""
