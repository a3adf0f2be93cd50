"""The droid pipeline's datasets: one per reality variant, and the validation demonstration."""

from __future__ import annotations

PIPELINE = "droid"
VALIDATION = "door_poseb"  # the 'door' reality measured with the second demonstration (Fig. 5.4)


def datasets(p) -> list[str]:
    return [*p["measure"]["variants"], VALIDATION]
