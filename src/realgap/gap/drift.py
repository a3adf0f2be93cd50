"""Drift is evidence: a parameter pushed far from its catalogued value is a symptom.

When an effect is missing, identification bends the parameters it has to stand in for it (a
hidden spring raises the hinge damping, a payload the masses of the upper links). An element
counts as drifted when its value lies more than DRIFT_Z catalogue spreads from the catalogue's
nominal value, or sits on a physical bound the nominal is not on. Only elements whose nominal
is a value of the scene (|nominal| > spread: masses, damping, armature; not an offset that is 0
when the effect is off) are judged: a payload of 2 kg is the effect's size, not a drift.
"""

from __future__ import annotations

import numpy as np

DRIFT_Z = 3.0  # catalogue spreads; a normal prior puts 0.3 % beyond 3 sigma
BOUND_TOL = 1e-3  # of the bound interval: "at a bound"


def reference(spec, elements) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(nominal, spread, judged) per element: the catalogue's value and prior width, and whether
    the element holds a scene value (see the module doc)."""
    cat = spec.catalogue
    nom = np.array([cat[e.effect].param(e.param).nominal[e.index] for e in elements])
    spread = np.array([cat[e.effect].param(e.param).spread for e in elements])
    judged = (spread > 0) & (np.abs(nom) > spread)
    return nom, spread, judged


def drifted(spec, elements, x: np.ndarray) -> list[dict]:
    """Elements of `elements` at values `x` that drifted: name, value, nominal, z, and a sentence."""
    nom, spread, judged = reference(spec, elements)
    lo = np.array([e.lower for e in elements])
    hi = np.array([e.upper for e in elements])
    tol = BOUND_TOL * (hi - lo)
    out = []
    for k, e in enumerate(elements):
        if not judged[k]:
            continue
        z = (x[k] - nom[k]) / spread[k]
        bound = ("lower" if x[k] <= lo[k] + tol[k] < nom[k] else
                 "upper" if x[k] >= hi[k] - tol[k] > nom[k] else None)
        if abs(z) > DRIFT_Z or bound:
            where = f"at its {bound} bound" if bound else f"{abs(z):.1f} catalogue spreads {'above' if z > 0 else 'below'}"
            out.append({"element": e.name, "value": float(x[k]), "nominal": float(nom[k]), "z": float(z),
                        "bound": bound, "text": f"{e.name} = {x[k]:.4g} {e.unit}, {where} its nominal {nom[k]:.4g}"})
    return out
