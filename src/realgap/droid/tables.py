"""Thesis Tab. 5.1 and 5.2 as Markdown."""

from __future__ import annotations

from realgap.spec import ModelSpec


def table_5_1(init: ModelSpec, identified: dict[str, ModelSpec], truth: dict[str, float] | None = None) -> str:
    names = init.free_names
    units = {e.name: e.unit for e in init.free}
    head = ["parameter", "unit", "mu_init", "sigma_init"]
    for v in identified:
        head += [f"{v} mu_opt", f"{v} sigma_opt"]
    if truth:
        head.append("hidden (door)")
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for k, n in enumerate(names):
        row = [n, units[n], f"{init.mean()[k]:.5g}", f"{init.std()[k]:.4g}"]
        for spec in identified.values():
            row += [f"{spec.mean()[k]:.5g}", f"{spec.std()[k]:.3g}"]
        if truth:
            row.append(f"{truth[n]:.5g}")
        lines.append("| " + " | ".join(row) + " |")
    note = ("\nSigma values are standard deviations. `hidden` is the stand-in reality's value "
            "(thesis Tab. 5.1, door without spring, mu_opt).\n")
    return "# Tab. 5.1: parameter distributions before and after identification\n\n" + "\n".join(lines) + "\n" + note


_LABELS = {"DR": "DR (mu_init, Sigma_init)", "DROID_noDR": "DROID w/o DR (mu_opt)",
           "DROID_DR": "DROID w/ DR (Phi*, widened prior where unidentified)",
           "DROID_DR_cma": "DROID w/ DR (mu_opt, Sigma_opt as CMA-ES left them)"}


def table_5_2(transfer: dict[str, dict], generalisation: dict[str, dict], env: dict) -> str:
    """Success, opening angle and steps of each policy in simulation and in reality."""
    methods = list(transfer)
    head = ["", ""] + [_LABELS.get(m, m) for m in methods]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]

    def row(metric, where, fmt):
        lines.append("| " + " | ".join([metric, where] + [fmt(transfer[m], where) for m in methods]) + " |")

    for where in ("sim", "real"):
        row("success rate (angle > 30°)", where, lambda t, w: f"{100 * t[f'{w}_success']:.1f}%")
    for where in ("sim", "real"):
        row("open angle [°] (mean ± std)", where, lambda t, w: f"{t[f'{w}_angle_mean']:.1f} ± {t[f'{w}_angle_std']:.1f}")
    for where in ("sim", "real"):
        row("steps to max angle (mean ± std)", where, lambda t, w: f"{t[f'{w}_steps_mean']:.1f} ± {t[f'{w}_steps_std']:.1f}")
    for where in ("sim", "real"):
        row("degrees per step", where, lambda t, w: f"{t[f'{w}_deg_per_step']:.2f}")
    n = transfer[methods[0]]["runs"]
    out = ["# Tab. 5.2: sim-to-real transfer of door-opening policies", "", *lines, "",
           f"{n} runs per cell, deterministic policy. Episodes start with the open hand around the knob "
           f"of the closed door (the demonstration's pre-grasp pose); at most {env['max_steps']} control steps of "
           f"{env['substeps']} ms. 'sim' is the model each policy was trained on; 'real' is the stand-in reality "
           "(hidden Tab. 5.1 parameters, sensor noise on every observation)."]
    if generalisation:
        out += ["", "## Generalisation (§5.3.4): a Phi* policy per knob position, in reality", "",
                "| knob shift along the door | success | open angle [°] |", "|---|---|---|"]
        out += [f"| {g['knob_shift_m'] * 100:+.0f} cm | {100 * g['real_success']:.1f}% | "
                f"{g['real_angle_mean']:.1f} ± {g['real_angle_std']:.1f} |" for g in generalisation.values()]
    return "\n".join(out) + "\n"
