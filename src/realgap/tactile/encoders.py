"""Encoders of tactile frames into one latent for simulation and reality (thesis §6.2.3).

A frame is the 72 taxel responses at one sample, each channel divided by its calibration scale
(evaluate.scales). The sim encoder is the encoder half of an autoencoder 72 → 16 → 72 trained
on simulated frames (MSE, mini-batches of 128); its training frames come from models whose
taxel dynamics are drawn from Ω*. The real encoder has the same architecture and is trained
supervised: real frames of an indentation → the sim encoder's latent of the same indentation
simulated with the calibrated model (paired samples), MSE.

Beyond the thesis, `align` > 0 then trains the three networks together for `align_epochs`: the
autoencoder's loss on simulated frames plus `align` times the pairs' latent error (the real
encoder's supervised loss, now also moving the sim encoder). A real frame does not determine its
simulated twin where an edge falls on a taxel; left alone, the sim latent keeps that detail and no
real encoder can reach it. The joint loss lets the sim latent drop what reality cannot reproduce
while it still has to reconstruct the simulated frames (README, "Encoders").
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
from torch import nn

from realgap.io import atomic_path


@dataclass(frozen=True)
class Config:
    latent: int = 16
    hidden: tuple[int, ...] = (128, 64)
    batch: int = 128
    epochs: int = 40
    lr: float = 1e-3
    seed: int = 0
    align: float = 0.0  # weight of the pairs' latent error in the joint phase (0: the thesis's two steps)
    align_epochs: int = 40

    @classmethod
    def from_params(cls, p) -> "Config":
        c = cls(latent=int(p["latent"]), hidden=tuple(int(h) for h in p["hidden"]), batch=int(p["batch"]),
                epochs=int(p["epochs"]), lr=float(p["lr"]), seed=int(p["seed"]),
                align=float(p.get("align", 0.0)), align_epochs=int(p.get("align_epochs", 40)))
        if c.latent < 1 or not c.hidden or c.batch < 1 or c.epochs < 1:
            raise ValueError(f"tactile.encode: latent, hidden, batch and epochs must be positive; got {c}")
        if c.align < 0 or (c.align > 0 and c.align_epochs < 1):
            raise ValueError(f"tactile.encode: align must be >= 0 and align_epochs positive; got align={c.align}, "
                             f"align_epochs={c.align_epochs}")
        return c


def _mlp(sizes: list[int]) -> nn.Sequential:
    layers: list[nn.Module] = []
    for a, b in zip(sizes[:-1], sizes[1:]):
        layers += [nn.Linear(a, b), nn.ELU()]
    return nn.Sequential(*layers[:-1])  # linear output


def encoder(n_in: int, cfg: Config) -> nn.Sequential:
    return _mlp([n_in, *cfg.hidden, cfg.latent])


def decoder(n_out: int, cfg: Config) -> nn.Sequential:
    return _mlp([cfg.latent, *reversed(cfg.hidden), n_out])


def _fit(model: nn.Module, x: np.ndarray, y: np.ndarray, cfg: Config, forward) -> list[float]:
    """Adam on the MSE of forward(model, x) against y in shuffled mini-batches; loss per epoch.
    One torch thread: the networks are tiny, and more threads only contend with the rollouts."""
    torch.set_num_threads(1)
    g = torch.Generator().manual_seed(cfg.seed)
    X, Y = torch.as_tensor(x, dtype=torch.float32), torch.as_tensor(y, dtype=torch.float32)
    opt = torch.optim.Adam(model.parameters(), lr=cfg.lr)
    losses = []
    for _ in range(cfg.epochs):
        perm = torch.randperm(len(X), generator=g)
        total = 0.0
        for i in range(0, len(X), cfg.batch):
            idx = perm[i:i + cfg.batch]
            loss = nn.functional.mse_loss(forward(model, X[idx]), Y[idx])
            opt.zero_grad()
            loss.backward()
            opt.step()
            total += float(loss.detach()) * len(idx)
        losses.append(total / len(X))
    return losses


def train_sim(frames: np.ndarray, cfg: Config) -> tuple[nn.Sequential, nn.Sequential, list[float]]:
    """The autoencoder on simulated frames (n, 72) -> (encoder, decoder, loss per epoch)."""
    torch.manual_seed(cfg.seed)
    enc, dec = encoder(frames.shape[1], cfg), decoder(frames.shape[1], cfg)
    ae = nn.Sequential(enc, dec)
    losses = _fit(ae, frames, frames, cfg, lambda m, x: m(x))
    return enc.eval(), dec.eval(), losses


def train_real(real: np.ndarray, sim: np.ndarray, sim_encoder: nn.Module, cfg: Config) -> tuple[nn.Sequential, list]:
    """The real encoder on paired frames: real (n, 72) -> sim_encoder(sim) (n, latent).

    Same architecture, and it starts from the sim encoder's weights: after calibration a real
    frame is already close to its simulated twin, so the sim encoder is the best guess before any
    pair is seen, and a few hundred pairs then only have to learn the difference."""
    torch.manual_seed(cfg.seed + 1)
    target = encode(sim_encoder, sim)
    enc = encoder(real.shape[1], cfg)
    enc.load_state_dict(sim_encoder.state_dict())
    losses = _fit(enc, real, target, cfg, lambda m, x: m(x))
    return enc.eval(), losses


def align(s_enc: nn.Sequential, s_dec: nn.Sequential, r_enc: nn.Sequential, frames: np.ndarray,
          real: np.ndarray, sim: np.ndarray, cfg: Config) -> list[dict]:
    """The joint phase, in place: Adam on MSE(s_dec(s_enc(f)), f) over simulated frames plus
    cfg.align * |r_enc(real) - s_enc(sim)|² over the pairs, divided by the batch's latent variance
    so that shrinking the latent buys nothing. Every epoch visits every frame once, with the pairs
    spread over the same number of batches. Losses per epoch: {'reconstruction', 'pairs'}."""
    torch.set_num_threads(1)
    torch.manual_seed(cfg.seed + 2)
    g = torch.Generator().manual_seed(cfg.seed + 2)
    F = torch.as_tensor(frames, dtype=torch.float32)
    R, P = torch.as_tensor(real, dtype=torch.float32), torch.as_tensor(sim, dtype=torch.float32)
    nets = (s_enc, s_dec, r_enc)
    opt = torch.optim.Adam([w for n in nets for w in n.parameters()], lr=cfg.lr)
    n_batch = -(-len(F) // cfg.batch)
    per = -(-len(P) // n_batch)
    for n in nets:
        n.train()
    out = []
    for _ in range(cfg.align_epochs):
        pf, pp = torch.randperm(len(F), generator=g), torch.randperm(len(P), generator=g)
        rec_sum = pair_sum = 0.0
        for i in range(n_batch):
            f = F[pf[i * cfg.batch:(i + 1) * cfg.batch]]
            j = pp[i * per:(i + 1) * per]
            z = s_enc(f)
            rec = nn.functional.mse_loss(s_dec(z), f)
            pairs = (((r_enc(R[j]) - s_enc(P[j])) ** 2).mean() / z.var(dim=0).mean().clamp_min(1e-8)
                     if len(j) else torch.zeros(()))
            loss = rec + cfg.align * pairs
            opt.zero_grad()
            loss.backward()
            opt.step()
            rec_sum, pair_sum = rec_sum + float(rec.detach()), pair_sum + float(pairs.detach())
        out.append({"reconstruction": rec_sum / n_batch, "pairs": pair_sum / n_batch})
    for n in nets:
        n.eval()
    return out


def encode(enc: nn.Module, frames: np.ndarray) -> np.ndarray:
    with torch.no_grad():
        return enc(torch.as_tensor(frames, dtype=torch.float32)).numpy().astype(float)


def save(path: Path, cfg: Config, n_in: int, **modules: nn.Module) -> Path:
    with atomic_path(path) as tmp:
        torch.save({"config": cfg.__dict__, "n_in": n_in, **{k: m.state_dict() for k, m in modules.items()}}, tmp)
    return Path(path)


def load(path: Path) -> dict[str, nn.Module]:
    """{'sim_encoder', 'sim_decoder', 'real_encoder'} as saved (eval mode)."""
    blob = torch.load(path, weights_only=True)
    c = blob["config"]
    cfg = Config(**{**c, "hidden": tuple(c["hidden"])})
    build = {"sim_encoder": encoder, "real_encoder": encoder, "sim_decoder": decoder}
    out = {}
    for k, make in build.items():
        if k in blob:
            m = make(blob["n_in"], cfg)
            m.load_state_dict(blob[k])
            out[k] = m.eval()
    return out


def minmax_mse(a: np.ndarray, b: np.ndarray, ref: np.ndarray) -> float:
    """MSE of a vs b after scaling every dimension to [0, 1] by ref's min and max (thesis Fig. 6.4
    standardises raw and encoded signals this way), so raw and latent MSEs are comparable."""
    lo, hi = ref.min(axis=0), ref.max(axis=0)
    span = np.where(hi - lo > 1e-12, hi - lo, 1.0)
    return float(np.mean(((a - b) / span) ** 2))
