"""Bottleneck estimators: observation history -> the bottleneck relative to the start (thesis 4.2.4).

GP: exact GP, zero mean, anisotropic RBF (one length scale per input) times a signal variance
plus Gaussian noise (Eq. 4.2), one independent GP per output in one batch (GPyTorch's
batch-independent multi-output pattern), hyper-parameters by maximising the marginal likelihood.
MLP: the thesis's baseline, two fully connected layers with leaky ReLU and tanh.

Inputs and outputs are standardised on the training data (the raw inputs mix metres, radians,
newtons and newton-metres); predictions are returned in metres.
"""

from __future__ import annotations

from contextlib import contextmanager
from pathlib import Path

import numpy as np
import torch

from realgap.io import atomic_path

FEATURES = ("pose", "rot", "wrench")  # per step: 3 + 3 + 6
CHOLESKY = 5000  # exact solves (Cholesky) up to this many samples: GPyTorch's default switches to CG at 800


@contextmanager
def one_thread():
    """Torch on one thread: on the shared 2-core machine its default pool oversubscribes the cores
    (an MLP fit took 48 s on the default threads and 7 s on one, at a load average of 21)."""
    before = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        yield
    finally:
        torch.set_num_threads(before)


def step_features(obs: dict) -> np.ndarray:
    """(B, K, 12) per-step observation vectors."""
    return np.concatenate([obs[k] for k in FEATURES], axis=-1)


def history(x: np.ndarray, steps: int) -> np.ndarray:
    """(B, K, d) -> (B, K-steps+1, steps*d): each row the last `steps` observations, oldest first."""
    k = x.shape[1]
    if k < steps:
        raise ValueError(f"{k} exploration steps; the estimator needs at least {steps}")
    return np.concatenate([x[:, i:k - steps + 1 + i] for i in range(steps)], axis=-1)


class _Scaler:
    def __init__(self, x: np.ndarray):
        self.mean, self.std = x.mean(0), np.maximum(x.std(0), 1e-9)

    def __call__(self, x):
        return (x - self.mean) / self.std


class GPEstimator:
    """Batch-independent multi-output exact GP over the last `steps` observations."""

    kind = "gp"

    def __init__(self, steps: int = 2):
        self.steps = steps
        self.model = self.likelihood = None
        self.rho = np.zeros(3)  # within-episode correlation of the per-step errors (episode_correlation)

    def _build(self, x: torch.Tensor, y: torch.Tensor):
        import gpytorch

        n_out = y.shape[-1]

        class _Model(gpytorch.models.ExactGP):
            def __init__(self, x, y, likelihood):
                super().__init__(x, y, likelihood)
                shape = torch.Size([n_out])
                self.mean_module = gpytorch.means.ZeroMean(batch_shape=shape)
                self.covar_module = gpytorch.kernels.ScaleKernel(
                    gpytorch.kernels.RBFKernel(ard_num_dims=x.shape[-1], batch_shape=shape), batch_shape=shape)

            def forward(self, x):
                return gpytorch.distributions.MultitaskMultivariateNormal.from_batch_mvn(
                    gpytorch.distributions.MultivariateNormal(self.mean_module(x), self.covar_module(x)))

        self.likelihood = gpytorch.likelihoods.MultitaskGaussianLikelihood(num_tasks=n_out)
        self.model = _Model(x, y, self.likelihood)

    def fit(self, x: np.ndarray, y: np.ndarray, iters: int = 100, lr: float = 0.1, subset: int = 500,
            seed: int = 0) -> list[float]:
        """Hyper-parameters by the marginal likelihood of a random `subset` of the samples (its
        cost grows with the cube of their number; the length scales do not need all of them),
        then the GP conditioned on every sample with those hyper-parameters."""
        import gpytorch

        torch.manual_seed(seed)
        self.xs, self.ys = _Scaler(x), _Scaler(y)
        xt = torch.as_tensor(self.xs(x), dtype=torch.float64)
        yt = torch.as_tensor(self.ys(y), dtype=torch.float64)
        idx = np.random.default_rng(seed).permutation(len(x))[:subset]
        self._build(xt[idx], yt[idx])
        self.model.double(), self.likelihood.double()
        self.model.train(), self.likelihood.train()
        opt = torch.optim.Adam(self.model.parameters(), lr=lr)
        mll = gpytorch.mlls.ExactMarginalLogLikelihood(self.likelihood, self.model)
        curve = []
        with gpytorch.settings.max_cholesky_size(CHOLESKY):
            for _ in range(iters):  # an optimiser loop (hyper-parameters), not a simulation loop
                opt.zero_grad()
                loss = -mll(self.model(*self.model.train_inputs), self.model.train_targets)
                loss.backward()
                opt.step()
                curve.append(float(loss.detach()))
        self.model.set_train_data(xt, yt, strict=False)
        self.model.eval(), self.likelihood.eval()
        return curve

    def predict(self, x: np.ndarray, noise: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """Mean and standard deviation [m] per output; `noise` adds the fitted Gaussian noise
        (the predictive distribution of a label) to the latent function's variance."""
        import gpytorch

        flat = x.reshape(-1, x.shape[-1])
        xt = torch.as_tensor(self.xs(flat), dtype=torch.float64)
        with torch.no_grad(), gpytorch.settings.max_cholesky_size(CHOLESKY):
            f = self.model(xt)
            d = self.likelihood(f) if noise else f
            mean, var = d.mean.numpy(), d.variance.numpy()
        mean = mean * self.ys.std + self.ys.mean
        std = np.sqrt(np.maximum(var, 0)) * self.ys.std
        return mean.reshape(*x.shape[:-1], -1), std.reshape(*x.shape[:-1], -1)

    def episode_correlation(self, episode_len: int) -> np.ndarray:
        """Per output, the correlation of the GP's errors between steps of one episode, from
        leave-one-episode-out residuals of the training data (consecutive blocks of
        `episode_len` rows): r_b = (K^-1)_bb^-1 (K^-1 y)_b, covariance (K^-1)_bb^-1 (exact for
        a GP). Steps of one episode share the start and the object, so their errors are not
        independent, and an aggregate over steps that assumed so would be overconfident."""
        import gpytorch

        x, y = self.model.train_inputs[0], self.model.train_targets  # (n, d), (n, outputs)
        with torch.no_grad(), gpytorch.settings.lazily_evaluate_kernels(False):
            k = self.model.covar_module(x).to_dense()  # (outputs, n, n)
            k = k + torch.diag_embed(self.likelihood.task_noises.detach()[:, None].expand(-1, len(x)))
            kinv = torch.cholesky_inverse(torch.linalg.cholesky(k))
            alpha = (kinv @ y.T.unsqueeze(-1)).squeeze(-1)  # (outputs, n)
        n_blocks = len(x) // episode_len
        num = den = 0.0
        for b in range(n_blocks):  # one small solve per training episode (48 of them)
            sl = slice(b * episode_len, (b + 1) * episode_len)
            cov = torch.linalg.inv(kinv[:, sl, sl])
            r = (cov @ alpha[:, sl].unsqueeze(-1)).squeeze(-1)
            z = (r / torch.sqrt(torch.diagonal(cov, dim1=-2, dim2=-1))).numpy()  # (outputs, L)
            num = num + z.sum(-1) ** 2 - (z ** 2).sum(-1)
            den = den + (episode_len - 1) * (z ** 2).sum(-1)
        self.rho = np.clip(num / den, 0.0, 1.0)
        return self.rho

    def hyper(self) -> dict:
        k = self.model.covar_module
        return {"lengthscale": k.base_kernel.lengthscale.detach().squeeze(1).tolist(),
                "outputscale": k.outputscale.detach().tolist(),
                "noise": self.likelihood.task_noises.detach().tolist(), "episode_correlation": self.rho.tolist()}

    def state(self) -> dict:
        return {"steps": self.steps, "rho": self.rho, "x": self.model.train_inputs[0], "y": self.model.train_targets,
                "xs": (self.xs.mean, self.xs.std), "ys": (self.ys.mean, self.ys.std),
                "model": self.model.state_dict(), "likelihood": self.likelihood.state_dict()}


class MLPEstimator:
    """Two fully connected layers, leaky ReLU then tanh (outputs scaled to the labels' range)."""

    kind = "mlp"

    def __init__(self, steps: int = 3, hidden: int = 64):
        self.steps, self.hidden = steps, hidden

    def _net(self, d_in: int, d_out: int):
        return torch.nn.Sequential(torch.nn.Linear(d_in, self.hidden), torch.nn.LeakyReLU(),
                                   torch.nn.Linear(self.hidden, d_out), torch.nn.Tanh())

    def fit(self, x: np.ndarray, y: np.ndarray, epochs: int = 2000, lr: float = 3e-3, weight_decay: float = 1e-4,
            seed: int = 0) -> list[float]:
        torch.manual_seed(seed)
        self.xs = _Scaler(x)
        self.yscale = np.abs(y).max(0) * 1.2 + 1e-9  # tanh's range covers the labels with room
        xt = torch.as_tensor(self.xs(x), dtype=torch.float32)
        yt = torch.as_tensor(y / self.yscale, dtype=torch.float32)
        self.net = self._net(x.shape[-1], y.shape[-1])
        opt = torch.optim.Adam(self.net.parameters(), lr=lr, weight_decay=weight_decay)
        curve = []
        for _ in range(epochs):  # full-batch training on ~1200 samples
            opt.zero_grad()
            loss = torch.mean((self.net(xt) - yt) ** 2)
            loss.backward()
            opt.step()
            curve.append(float(loss.detach()))
        return curve

    def predict(self, x: np.ndarray) -> np.ndarray:
        flat = x.reshape(-1, x.shape[-1])
        with torch.no_grad():
            out = self.net(torch.as_tensor(self.xs(flat), dtype=torch.float32)).numpy() * self.yscale
        return out.reshape(*x.shape[:-1], -1)

    def state(self) -> dict:
        return {"steps": self.steps, "hidden": self.hidden, "xs": (self.xs.mean, self.xs.std), "yscale": self.yscale,
                "net": self.net.state_dict()}


def save(est, path: Path) -> None:
    with atomic_path(path) as tmp:
        torch.save({"kind": est.kind, **est.state()}, tmp)


def load(path: Path):
    s = torch.load(path, weights_only=False)
    if s["kind"] == "gp":
        est = GPEstimator(s["steps"])
        est.xs, est.ys = _Scaler.__new__(_Scaler), _Scaler.__new__(_Scaler)
        (est.xs.mean, est.xs.std), (est.ys.mean, est.ys.std) = s["xs"], s["ys"]
        est._build(s["x"], s["y"])
        est.model.double(), est.likelihood.double()
        est.model.load_state_dict(s["model"]), est.likelihood.load_state_dict(s["likelihood"])
        est.model.eval(), est.likelihood.eval()
        est.rho = np.asarray(s.get("rho", np.zeros(3)))
        return est
    est = MLPEstimator(s["steps"], s["hidden"])
    est.xs = _Scaler.__new__(_Scaler)
    est.xs.mean, est.xs.std = s["xs"]
    est.yscale = s["yscale"]
    est.net = est._net(len(est.xs.mean), len(est.yscale))
    est.net.load_state_dict(s["net"])
    return est


# ---- aggregation over the exploration (Eq. 4.4 and the alternatives) ------------------------
def eq_4_4(mean: np.ndarray, std: np.ndarray) -> np.ndarray:
    """Thesis Eq. 4.4: per axis, the estimates weighted by 1 - sigma (sigma in metres), over the
    step axis -2. (B, N, 3) -> (B, 3)."""
    w = 1.0 - std
    return (w * mean).sum(-2) / w.sum(-2)


def inverse_variance(mean: np.ndarray, std: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per axis, weights 1/sigma^2: the aggregate and its standard deviation, if the steps' errors
    were independent. (B, N, 3) -> (B, 3), (B, 3)."""
    w = 1.0 / np.maximum(std, 1e-9) ** 2
    return (w * mean).sum(-2) / w.sum(-2), 1.0 / np.sqrt(w.sum(-2))


def running_inverse_variance(mean: np.ndarray, std: np.ndarray, rho=0.0) -> tuple[np.ndarray, np.ndarray]:
    """The inverse-variance aggregate after each step and its standard deviation when the steps'
    errors have correlation `rho` (per axis) with each other: with w = 1/sigma^2,
    Var = (sum w + rho ((sum 1/sigma)^2 - sum w)) / (sum w)^2; rho = 0 is the independent case
    (1/sqrt(sum w)), rho = 1 a fully shared error. (B, N, 3) -> (B, N, 3), (B, N, 3)."""
    s = np.maximum(std, 1e-9)
    w = 1.0 / s ** 2
    cw, c1 = np.cumsum(w, axis=-2), np.cumsum(1.0 / s, axis=-2)
    var = (cw + np.asarray(rho) * (c1 ** 2 - cw)) / cw ** 2
    return np.cumsum(w * mean, axis=-2) / cw, np.sqrt(var)


def effective_steps(std: np.ndarray, rho) -> np.ndarray:
    """How many independent steps the aggregate of these N steps is worth: N (1/sum w) / Var."""
    _, sd = running_inverse_variance(np.zeros_like(std), std, rho)
    return std.shape[-2] / (np.sum(1.0 / np.maximum(std, 1e-9) ** 2, axis=-2) * sd[..., -1, :] ** 2)
