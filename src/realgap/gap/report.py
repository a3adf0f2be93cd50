"""One static HTML page per model vs measurements: overlays, residual heat-map, effect ranking,
error per model revision. No server: figures are embedded PNGs."""

from __future__ import annotations

import base64
import html
import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from realgap.sim.modes import comparison_mode  # noqa: E402


def _png(fig) -> str:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90)
    plt.close(fig)
    return base64.b64encode(buf.getvalue()).decode()


def _overlay(t, real, sim, channels, unit):
    C = len(channels)
    fig, axes = plt.subplots(C, 1, figsize=(9, 1.0 + 10.0 * C / 7), sharex=True, squeeze=False)
    axes = axes[:, 0]
    for j, ax in enumerate(axes):
        ax.plot(t, real[:, j], color="k", lw=0.8, label="measured (mean of trials)")
        ax.plot(t, sim[:, j], color="tab:red", lw=1.0, ls="--", label="model")
        ax.set_ylabel(f"{channels[j]}\n[{unit}]", fontsize=8)
    axes[0].legend(fontsize=7, loc="upper right")
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    return fig


def _heatmap(t, resid, group, unit):
    C = resid.shape[1]
    fig, ax = plt.subplots(figsize=(9, 2.8))
    lim = float(np.abs(resid).max()) or 1.0
    im = ax.imshow(resid.T, aspect="auto", cmap="RdBu_r", vmin=-lim, vmax=lim,
                   extent=(t[0], t[-1], C + 0.5, 0.5), interpolation="nearest")
    ax.set(xlabel="t [s]", ylabel=f"channel ({group})", yticks=range(1, C + 1),
           title=f"residual measured - model [{unit}]")
    fig.colorbar(im, ax=ax)
    fig.tight_layout()
    return fig


def shares(ranking: list[dict]) -> list[tuple[str, float, bool]]:
    """(label, share [0-1], tied) per bar: re-identification's share once, and each effect's own
    share beyond it (the refit of an effect re-identifies the spec's parameters too)."""
    cur = next((e["predicted_reduction"] for e in ranking if e["effect"] == "current_parameters"), 0.0)
    out = []
    for e in ranking[:10]:
        if e["effect"] == "current_parameters":
            out.append(("re-identification", cur, False))
        else:
            out.append((e["effect"], max(0.0, e["predicted_reduction"] - cur), bool(e.get("ties"))))
    return out


def _ranking(ranking):
    bars = shares(ranking)[::-1]
    fig, ax = plt.subplots(figsize=(7, 0.35 * len(bars) + 1.2))
    labels = [f"{n} (tie)" if tie else n for n, _, tie in bars]
    colors = ["tab:gray" if n == "re-identification" else "tab:orange" if tie else "tab:blue" for n, _, tie in bars]
    ax.barh(labels, [100 * v for _, v, _ in bars], color=colors, hatch=None)
    for k, (_, v, tie) in enumerate(bars):
        ax.text(100 * v + 1, k, f"{100 * v:.0f} %" + ("  tied" if tie else ""), va="center", fontsize=7)
    ax.set(xlabel="share of squared error removed [%]: re-identification alone, and each effect beyond it",
           xlim=(0, 110), title="refitted candidates (a description, not a recommendation)")
    ax.xaxis.label.set_size(8)
    fig.tight_layout()
    return fig


def _revisions(revs, unit):
    fig, ax = plt.subplots(figsize=(7, 3))
    ax.plot(range(len(revs)), [r["rmse"] for r in revs], "o-", color="tab:green")
    ax.set(xlabel="model revision", ylabel=f"RMSE [{unit}]", title="error per model revision")
    ax.set_xticks(range(len(revs)))
    fig.tight_layout()
    return fig


def render(spec, measurements, cmp: dict, diag: dict | None, revs: list[dict], title: str,
           notes: tuple[str, ...] = ()) -> str:
    """The report page as an HTML string."""
    mode = comparison_mode(measurements)
    sim = mode.mean_signal(spec)
    t = mode.observed.t
    real = mode.observed.y.mean(axis=0)
    u = mode.unit
    esc = html.escape
    parts = [f"<!doctype html><html><head><meta charset='utf-8'><title>{esc(title)}</title>",
             "<style>body{font-family:sans-serif;max-width:980px;margin:2em auto}table{border-collapse:collapse}"
             "td,th{border:1px solid #ccc;padding:2px 8px;text-align:right}img{max-width:100%}</style></head><body>",
             f"<h1>{esc(title)}</h1>",
             f"<p id='summary'>Model <code>{esc(spec.source)}</code> (effects: {esc(', '.join(spec.effects) or 'none')}) "
             f"against {cmp['trials']} trials: RMSE <b id='rmse'>{cmp['rmse']:.4f}</b> {u}.</p>",
             f"<h2>Error per channel</h2><table id='channels'><tr><th>channel</th><th>RMSE [{u}]</th><th>NRMSE</th></tr>"]
    change = cmp.get("per_channel_change", {})  # with a previous revision: before -> after per channel
    if change:
        parts[-1] = parts[-1].replace("<th>NRMSE</th>", "<th>NRMSE</th><th>previous revision</th><th>change</th>")
    for k, v in cmp["rmse_per_channel"].items():
        prev = (f"<td>{change[k]['before']:.4f}</td><td>{change[k]['change']:+.0%}</td>" if k in change else "")
        parts.append(f"<tr><td>{k}</td><td>{v:.4f}</td><td>{cmp['nrmse_per_channel'][k]:.3f}</td>{prev}</tr>")
    parts.append("</table>")
    parts += [f"<p class='worse'><b>{esc(w['channel'])} got worse</b> ({w['rise']:+.0%}): {esc(w['reason'])}</p>"
              for w in cmp.get("worse_channels", [])]
    parts.append("<h2>Where the model fails</h2><ul id='segments'>")
    parts += [f"<li>{esc(s['text'])}</li>" for s in cmp["worst_segments"]]
    parts.append("</ul>")
    parts += [f"<p class='note'>{esc(n)}</p>" for n in notes]
    if diag:
        parts.append(f"<h2>Diagnosis</h2><p id='verdict'><b>{esc(diag['verdict'])}</b>: {esc(diag['explanation'])}</p>")
        if diag.get("drift"):
            parts.append("<p id='drift'>Drift: " + esc("; ".join(d["text"] for d in diag["drift"])) + "</p>")
        parts.append(f"<img id='ranking' alt='effect ranking' src='data:image/png;base64,{_png(_ranking(diag['ranking']))}'>")
    parts.append(f"<h2>Measured vs model</h2><img id='overlay' alt='overlays' src='data:image/png;base64,{_png(_overlay(t, real, sim, mode.channels, u))}'>")
    parts.append(f"<h2>Residual</h2><img id='heatmap' alt='residual heat-map' "
                 f"src='data:image/png;base64,{_png(_heatmap(t, real - sim, mode.fit, u))}'>")
    if revs:
        parts.append(f"<h2>Model revisions</h2><img id='revisions' alt='error per revision' "
                     f"src='data:image/png;base64,{_png(_revisions(revs, u))}'>")
        # per channel against the revision before each on the same data (realgap.gap.revisions)
        parts += [f"<p class='worse'>revision {k} ({esc(r['command'])}): <b>{esc(w['channel'])} got worse</b> "
                  f"({w['before']:.4f} -> {w['after']:.4f}, {w['rise']:+.0%}): {esc(w['reason'])}</p>"
                  for k, r in enumerate(revs) for w in r.get("worse_channels", [])]
    parts.append("</body></html>")
    return "\n".join(parts)
