"""Per-channel error across model revisions (`realgap history`): which channel got worse, and why.

A fit of the total error is free to trade error between channels, so a revision that lowers the
total may raise one joint's error. Each recorded revision with per-channel RMSEs is set beside the
last earlier revision of a different spec on the same data; a channel whose RMSE rose by more
than `WORSE` is flagged with its likely reason, read off the two specs:

* a parameter that acts on that channel moved in the revision (traded between joints), named
  with its old and new value;
* or nothing that acts on it moved: the added effect does not reach the channel.

What acts on a channel comes from the scene: an element labelled with a joint acts on that joint,
one labelled with a body on every joint that carries the body (the joints from it to the root),
an unlabelled one on every channel. Channels are matched to joints where the fitted group has one
channel per joint of the task; otherwise every element counts as acting on every channel.
"""

from __future__ import annotations

from typing import Callable

from realgap.gap.compare import WORSE
from realgap.sim.scene import load_model
from realgap.spec import ModelSpec, SpecError
from realgap.tasks import get_task

MOVED = 1e-3  # an element moved when its value changed by more than this share of its prior spread


def _values(spec: ModelSpec) -> dict[str, tuple[float, float, str, str]]:
    """Every element of every effect of the task: name -> (value, spread, effect, label). Effects
    the spec leaves out are at their catalogue nominal (as the model is)."""
    out = {}
    given = {e.name: e.mean for e in spec.elements()}
    for eff in spec.catalogue.values():
        for p in eff.params:
            for i, n in enumerate(p.element_names(eff.name)):
                scale = p.spread or max(abs(p.nominal[i]), 1.0)
                out[n] = (given.get(n, p.nominal[i]), scale, eff.name, p.labels[i] if p.labels else "")
    return out


def _reach(task_name: str) -> tuple[list[str], Callable[[str], set[int]]]:
    """The fitted group's channels and a map label -> indices of the channels an element with it acts on."""
    task = get_task(task_name)
    channels = list(task.group(task.fit).channels)
    every = set(range(len(channels)))
    if len(channels) != len(task.joints):
        return channels, lambda label: every
    model = load_model(task)
    import mujoco

    jid = {model.joint(j).id: k for k, j in enumerate(task.joints)}

    def carried(body: int) -> set[int]:  # channels of the joints from `body` to the root
        out = set()
        while body > 0:
            out |= {jid[j] for j in range(model.body_jntadr[body], model.body_jntadr[body] + model.body_jntnum[body])
                    if j in jid}
            body = model.body_parentid[body]
        return out

    def reach(label: str) -> set[int]:
        if label in task.joints:
            return {task.joints.index(label)}
        if label and mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, label) >= 0:
            return carried(model.body(label).id)
        return every

    return channels, reach


def likely_reason(before: dict, after: dict, channel: str) -> str:
    """Why `channel` may have got worse from spec `before` to spec `after` (spec dicts)."""
    try:
        old, new = ModelSpec.from_dict(before), ModelSpec.from_dict(after)
    except (SpecError, KeyError, TypeError) as exc:
        return f"the revisions' specs cannot be compared ({exc})"
    channels, reach = _reach(new.task)
    if channel not in channels:
        return f"{channel} is not a channel of task {new.task}'s fitted group"
    c = channels.index(channel)
    v0, v1 = _values(old), _values(new)
    moved = sorted(((abs(v1[n][0] - v0[n][0]) / v1[n][1], n) for n in v1 if n in v0
                    if abs(v1[n][0] - v0[n][0]) > MOVED * v1[n][1] and c in reach(v1[n][3])), reverse=True)
    added = sorted(set(new.effects) - set(old.effects))
    if moved:
        names = ", ".join(f"{n} {v0[n][0]:.4g} -> {v1[n][0]:.4g}" for _, n in moved[:3])
        more = f" and {len(moved) - 3} more" if len(moved) > 3 else ""
        return (f"a parameter traded between joints: {names}{more} moved in this revision and act(s) on {channel}; "
                f"check them against what they should be")
    if added:
        return (f"the new effect {', '.join(added)} does not reach {channel} and nothing that acts on {channel} "
                "moved: the rise comes from elsewhere (coupled dynamics, or a different log)")
    return f"no parameter that acts on {channel} moved: the rise comes from elsewhere (coupled dynamics, or the data)"


def revision_changes(revs: list[dict]) -> list[dict]:
    """`revs` (tracking.revisions(specs=True)) with, on each revision that recorded per-channel
    RMSEs, `per_channel_change` against the last earlier revision of another spec on the same data
    (`compared_with`: its index) and `worse_channels` with their likely reason."""
    out = []
    for k, r in enumerate(revs):
        r = {key: v for key, v in r.items() if key != "spec"}
        prev = next((j for j in range(k - 1, -1, -1)
                     if revs[j]["rmse_per_channel"] and revs[j]["data"] == r["data"]
                     and revs[j].get("spec") != revs[k].get("spec")), None) if r["rmse_per_channel"] else None
        if prev is not None:
            before, after = revs[prev]["rmse_per_channel"], r["rmse_per_channel"]
            change = {c: {"before": before[c], "after": a, "change": a / before[c] - 1.0 if before[c] > 0 else 0.0}
                      for c, a in after.items() if c in before}
            worse = [{"channel": c, "before": v["before"], "after": v["after"], "rise": v["change"],
                      "reason": likely_reason(revs[prev]["spec"], revs[k]["spec"], c)
                      if revs[prev].get("spec") and revs[k].get("spec") else "the revisions' specs were not recorded"}
                     for c, v in change.items() if v["change"] > WORSE]
            r.update(compared_with=prev, per_channel_change=change, worse_channels=worse)
        out.append(r)
    return out


def channel_order(changes: dict) -> list[str]:
    """Channels in their natural order (tau2 before tau10)."""
    return sorted(changes, key=lambda c: (c.rstrip("0123456789"), int(c[len(c.rstrip("0123456789")):] or 0)))

