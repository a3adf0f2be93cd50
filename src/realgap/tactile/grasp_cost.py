"""The grasp cost C of thesis Eq. 6.2 and the reward R = 5 − C/10, on the hand scene's sensordata.

C = C_tactile + C_object + C_hand + C_lift^object + C_lift^hand with
  C_tactile = 5 if either fingertip reads nothing, else −2 − (S'_index + S'_thumb) / 72,
  C_object  = 100 ‖P_object^init − P_object‖,
  C_hand    = 300 (‖P_object − P_index‖ + ‖P_object − P_thumb‖),
  C_lift^hand   = 5 if the hand is below its initial height, else 0,
  C_lift^object = 5 if the object is below its initial height, else −200 (z_object − z_object^init).

S' sums a fingertip's 72 taxel signals. The thesis scales them "to comparable ranges" without
saying how; here a taxel's signal is its touch force divided by `taxel_scale` and clipped to
[0, 1] (an activated taxel reads 1), so S' counts activated taxels and the bound of C_tactile is
−2 − 144/72 = −4. "Reads nothing" is S' below `contact` (one taxel at `contact` of its scale);
"below its initial height" allows `below` (1 mm) for contacts settling.
The hand's and object's positions are the framepos sensors `hand_pos`, `object_pos`, the
fingertips' `index_tip`, `thumb_tip` (sites on the pads' crowns).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np


@dataclass(frozen=True)
class Layout:
    """Where each quantity sits in the scene's sensordata."""

    hand: slice
    obj: slice
    index_tip: slice
    thumb_tip: slice
    index_taxels: np.ndarray
    thumb_taxels: np.ndarray

    @classmethod
    def of(cls, model: mujoco.MjModel) -> "Layout":
        def adr(name):
            i = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, name)
            if i < 0:
                raise KeyError(f"grasp cost: the scene has no sensor {name!r}")
            return int(model.sensor_adr[i]), int(model.sensor_dim[i])

        def sl(name):
            a, n = adr(name)
            return slice(a, a + n)

        def taxels(finger):
            names = [model.sensor(i).name for i in range(model.nsensor)]
            idx = [adr(n)[0] for n in names if n.startswith(f"{finger}_taxel")]
            if not idx:
                raise KeyError(f"grasp cost: the scene has no {finger}_taxel sensors")
            return np.array(idx)

        return cls(sl("hand_pos"), sl("object_pos"), sl("index_tip"), sl("thumb_tip"), taxels("index"), taxels("thumb"))


@dataclass(frozen=True)
class GraspCost:
    layout: Layout
    hand0: np.ndarray  # initial hand position (3,)
    object0: np.ndarray  # initial object position (3,)
    taxel_scale: float = 0.05  # N: the touch force of an activated taxel
    contact: float = 0.5  # S' below this: the fingertip "reads nothing"
    below: float = 1e-3  # m: "below its initial height" means lower by more than this (contact settling)

    def activation(self, sens: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """S' of the index and the thumb for sensordata (..., nsensordata): activated taxels."""
        act = lambda idx: np.clip(sens[..., idx] / self.taxel_scale, 0.0, 1.0).sum(axis=-1)  # noqa: E731
        return act(self.layout.index_taxels), act(self.layout.thumb_taxels)

    def terms(self, sens: np.ndarray) -> dict[str, np.ndarray]:
        """Each term of Eq. 6.2 for sensordata (..., nsensordata)."""
        L = self.layout
        s_index, s_thumb = self.activation(sens)
        touching = (s_index >= self.contact) & (s_thumb >= self.contact)
        obj, hand = sens[..., L.obj], sens[..., L.hand]
        dz_obj = obj[..., 2] - self.object0[2]
        return {
            "tactile": np.where(touching, -2.0 - (s_index + s_thumb) / 72.0, 5.0),
            "object": 100.0 * np.linalg.norm(obj - self.object0, axis=-1),
            "hand": 300.0 * (np.linalg.norm(obj - sens[..., L.index_tip], axis=-1)
                             + np.linalg.norm(obj - sens[..., L.thumb_tip], axis=-1)),
            "lift_object": np.where(dz_obj < -self.below, 5.0, -200.0 * dz_obj),
            "lift_hand": np.where(hand[..., 2] < self.hand0[2] - self.below, 5.0, 0.0),
        }

    def __call__(self, states, sens: np.ndarray, actions=None) -> np.ndarray:
        """C at every sample (..., ) — the MPPI cost signature (states, sensordata, actions)."""
        return sum(self.terms(sens).values())


def reward(cost: np.ndarray) -> np.ndarray:
    """The student's reward (thesis §6.2.5): R = 5 − C / 10."""
    return 5.0 - np.asarray(cost) / 10.0
