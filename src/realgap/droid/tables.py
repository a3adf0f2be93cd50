"""Thesis Tab. 5.1 as Markdown: initial and identified distributions per door variant."""

from __future__ import annotations

from realgap.gap.spec import ModelSpec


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
