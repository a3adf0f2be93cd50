"""Bottleneck estimators: observation history -> the bottleneck relative to the start (thesis 4.2.4).

GP: exact GP, zero mean, anisotropic RBF (one length scale per input) times a signal variance
plus Gaussian noise (Eq. 4.2), one independent GP per output in one batch (the batch-independent
multi-output pattern, as a GPyTorch batch of GPs), hyper-parameters by maximising the marginal
likelihood.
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

FEATURES = ("pose", "rot", "wrench")  # per step: 3 + 3 + 6; "force_dir" (2) adds the lateral force's direction
LOG_CHI2_1 = -1.2703628454614782  # E[log z^2] for z ~ N(0, 1): a squared residual's log is biased by this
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


def _force_dir(obs: dict) -> np.ndarray:
    """The unit direction of the lateral (hand x-y) force: against a wall, the wall's normal, which
    points from the tool to the hole's axis; a length-free input, as the offset is the clearance."""
    f = obs["wrench"][..., :2]
    return f / np.maximum(np.linalg.norm(f, axis=-1, keepdims=True), 1e-6)


def step_features(obs: dict, features=FEATURES) -> np.ndarray:
    """(B, K, d) per-step observation vectors: the named groups, in order."""
    unknown = set(features) - {"pose", "rot", "wrench", "force_dir"}
    if unknown:
        raise ValueError(f"bottleneck.train.features: unknown {sorted(unknown)}; expected pose, rot, wrench, force_dir")
    return np.concatenate([_force_dir(obs) if k == "force_dir" else obs[k] for k in features], axis=-1)


def history(x: np.ndarray, steps: int) -> np.ndarray:
    """(B, K, d) -> (B, K-steps+1, steps*d): each row the last `steps` observations, oldest first."""
    k = x.shape[1]
    if k < steps:
        raise ValueError(f"{k} exploration steps; the estimator needs at least {steps}")
    return np.concatenate([x[:, i:k - steps + 1 + i] for i in range(steps)], axis=-1)


def latest_pose(obs: dict, steps: int) -> np.ndarray:
    """The tool position of the newest observation in each history window: (B, K-steps+1, 3)."""
    return obs["pose"][:, steps - 1:]


def estimates(est, obs: dict) -> tuple[np.ndarray, np.ndarray | None]:
    """Per-step estimates of the bottleneck relative to the start (and the GP's std): the
    estimators predict it relative to the newest window's tool position, which is added back."""
    h = history(step_features(obs, est.features), est.steps)
    here = latest_pose(obs, est.steps)
    if isinstance(est, GPEstimator):
        mu, sd = est.predict(h)
        return mu + here, sd
    return est.predict(h) + here, None


class _Scaler:
    def __init__(self, x: np.ndarray):
        self.mean, self.std = x.mean(0), np.maximum(x.std(0), 1e-9)

    def __call__(self, x):
        return (x - self.mean) / self.std


class GPEstimator:
    """Batch-independent multi-output exact GP over the last `steps` observations.

    One independent GP per output as a batch of GPs (kernel, noise and marginal likelihood per
    output, summed), not GPyTorch's multitask wrapper: that interleaves the outputs into one
    (n·outputs)² covariance and factorises it densely, 9x the cost of the per-output factors
    for the same model. Predictions use the training data's Cholesky factors, computed once."""

    kind = "gp"
    CHUNK = 2048  # test rows per kernel block: (outputs, CHUNK, n) doubles stay ~50 MB at n = 1152

    def __init__(self, steps: int = 2, features=FEATURES):
        self.steps, self.features = steps, tuple(features)
        self.model = self.likelihood = None
        self.noise_model = None  # input-dependent noise (fit_noise), else the likelihood's constant one
        self.rho = np.zeros(3)  # within-episode correlation of the per-step errors (episode_correlation)

    def _build(self, x: torch.Tensor, y: torch.Tensor):
        """The model on (n, d) inputs and (n, outputs) targets (standardised)."""
        import gpytorch

        n_out = y.shape[-1]
        shape = torch.Size([n_out])

        class _Model(gpytorch.models.ExactGP):
            def __init__(self, x, y, likelihood):
                super().__init__(x, y, likelihood)
                self.mean_module = gpytorch.means.ZeroMean(batch_shape=shape)
                self.covar_module = gpytorch.kernels.ScaleKernel(
                    gpytorch.kernels.RBFKernel(ard_num_dims=x.shape[-1], batch_shape=shape), batch_shape=shape)

            def forward(self, x):
                return gpytorch.distributions.MultivariateNormal(self.mean_module(x), self.covar_module(x))

        self.likelihood = gpytorch.likelihoods.GaussianLikelihood(batch_shape=shape)
        self.model = _Model(x.expand(n_out, *x.shape), y.T.contiguous(), self.likelihood)
        self.model.double(), self.likelihood.double()

    def _noise(self) -> torch.Tensor:
        return self.likelihood.noise.detach().reshape(-1)  # (outputs,)

    def _kernel(self, a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
        import gpytorch

        with torch.no_grad(), gpytorch.settings.lazily_evaluate_kernels(False):
            return self.model.covar_module(a, b).to_dense()  # (outputs, len(a), len(b))

    def _condition(self, x: torch.Tensor, y: torch.Tensor) -> None:
        """Condition on (n, d), (n, outputs) standardised samples: K + noise's Cholesky factor and K^-1 y."""
        self.x, self.y = x, y
        k = self._kernel(x, x) + torch.diag_embed(self._noise()[:, None].expand(-1, len(x)))
        self._chol = torch.linalg.cholesky(k)
        self._alpha = torch.cholesky_solve(y.T.unsqueeze(-1), self._chol).squeeze(-1)  # (outputs, n)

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
        self.model.train(), self.likelihood.train()
        opt = torch.optim.Adam(self.model.parameters(), lr=lr)
        mll = gpytorch.mlls.ExactMarginalLogLikelihood(self.likelihood, self.model)
        curve = []
        with gpytorch.settings.max_cholesky_size(CHOLESKY):
            for _ in range(iters):  # an optimiser loop (hyper-parameters), not a simulation loop
                opt.zero_grad()
                loss = -mll(self.model(*self.model.train_inputs), self.model.train_targets).sum()
                loss.backward()
                opt.step()
                curve.append(float(loss.detach()))
        self.model.eval(), self.likelihood.eval()
        self._condition(xt, yt)
        return curve

    def _posterior(self, xt: torch.Tensor, var: bool = True) -> tuple[torch.Tensor, torch.Tensor | None]:
        """Latent mean and variance (outputs, m) at standardised inputs, a block of rows at a time."""
        means, variances = [], []
        scale = self.model.covar_module.outputscale.detach()[:, None]
        for i in range(0, len(xt), self.CHUNK):  # memory blocks, not a simulation loop
            ks = self._kernel(xt[i:i + self.CHUNK], self.x)  # (outputs, m, n)
            means.append((ks @ self._alpha.unsqueeze(-1)).squeeze(-1))
            if var:
                v = torch.linalg.solve_triangular(self._chol, ks.transpose(-1, -2), upper=False)
                variances.append(scale - (v ** 2).sum(-2))
        return torch.cat(means, -1), (torch.cat(variances, -1) if var else None)

    def predict(self, x: np.ndarray, noise: bool = True, var: bool = True) -> tuple[np.ndarray, np.ndarray | None]:
        """Mean and standard deviation [m] per output; `noise` adds the noise (the noise model's,
        else the constant one: the predictive distribution of a label) to the latent function's
        variance; `var` False skips the variance (None)."""
        flat = x.reshape(-1, x.shape[-1])
        xt = torch.as_tensor(self.xs(flat), dtype=torch.float64)
        mean, v = self._posterior(xt, var)
        mean = mean.T.numpy() * self.ys.std + self.ys.mean
        if not var:
            return mean.reshape(*x.shape[:-1], -1), None
        v = np.maximum(v.T.numpy(), 0)
        if noise and self.noise_model is None:
            v = v + self._noise().numpy()
        v = v * self.ys.std ** 2
        if noise and self.noise_model is not None:
            v = v + self.noise_var(flat)
        return mean.reshape(*x.shape[:-1], -1), np.sqrt(v).reshape(*x.shape[:-1], -1)

    def noise_var(self, x: np.ndarray) -> np.ndarray:
        """The input-dependent noise variance [m^2] of the noise model (fit_noise), (n, outputs)."""
        g, _ = self.noise_model.predict(x, noise=False, var=False)
        return np.exp(g - LOG_CHI2_1)

    def _loo(self, noise_std: torch.Tensor | None = None):
        """K^-1 and K^-1 y of the training data (standardised units), with the likelihood's noise
        or a per-sample noise std (outputs, n) on the diagonal."""
        diag = self._noise()[:, None].expand(-1, len(self.x)) if noise_std is None else noise_std ** 2
        k = self._kernel(self.x, self.x)
        kinv = torch.cholesky_inverse(torch.linalg.cholesky(k + torch.diag_embed(diag)))
        alpha = (kinv @ self.y.T.unsqueeze(-1)).squeeze(-1)  # (outputs, n)
        return kinv, alpha

    def fit_noise(self, iters: int = 60, lr: float = 0.1, subset: int = 500, seed: int = 0) -> list[float]:
        """Input-dependent noise, as a "most likely heteroscedastic" GP (Kersting et al. 2007): a
        second GP on the log of each training sample's squared leave-one-out residual (exact for a
        GP: r_i = (K^-1 y)_i / (K^-1)_ii), same inputs. The constant noise of Eq. 4.2 gives every
        step the same sigma, so a step that locates the bottleneck to 1 mm and one that says
        nothing about it weigh alike; this noise model tells them apart from the training data."""
        kinv, alpha = self._loo()
        r = (alpha / torch.diagonal(kinv, dim1=-2, dim2=-1)).T.numpy() * self.ys.std  # (n, outputs) [m]
        x = self.x.numpy() * self.xs.std + self.xs.mean
        self.noise_model = GPEstimator(self.steps, self.features)
        return self.noise_model.fit(x, np.log(r ** 2 + 1e-12), iters=iters, lr=lr, subset=subset, seed=seed)

    def episode_correlation(self, episode_len: int) -> np.ndarray:
        """Per output, the correlation of the GP's errors between steps of one episode, from
        leave-one-episode-out residuals of the training data (consecutive blocks of
        `episode_len` rows): r_b = (K^-1)_bb^-1 (K^-1 y)_b, covariance (K^-1)_bb^-1 (exact for
        a GP). Steps of one episode share the start and the object, so their errors are not
        independent, and an aggregate over steps that assumed so would be overconfident."""
        x = self.x
        noise_std = None
        if self.noise_model is not None:  # the per-sample noise of fit_noise, in standardised units
            raw = x.numpy() * self.xs.std + self.xs.mean
            noise_std = torch.as_tensor(np.sqrt(self.noise_var(raw)) / self.ys.std, dtype=torch.float64).T
        kinv, alpha = self._loo(noise_std)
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
                "noise": self._noise().tolist(), "episode_correlation": self.rho.tolist(),
                "noise_model": self.noise_model is not None}

    def state(self) -> dict:
        return {"steps": self.steps, "features": self.features, "rho": self.rho, "x": self.x,
                "y": self.y, "xs": (self.xs.mean, self.xs.std), "ys": (self.ys.mean, self.ys.std),
                "model": self.model.state_dict(), "likelihood": self.likelihood.state_dict(),
                "noise": None if self.noise_model is None else self.noise_model.state()}


class MLPEstimator:
    """Two fully connected layers, leaky ReLU then tanh (outputs scaled to the labels' range)."""

    kind = "mlp"

    def __init__(self, steps: int = 3, hidden: int = 64, features=FEATURES):
        self.steps, self.hidden, self.features = steps, hidden, tuple(features)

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
        return {"steps": self.steps, "hidden": self.hidden, "features": self.features, "xs": (self.xs.mean, self.xs.std),
                "yscale": self.yscale, "net": self.net.state_dict()}


def save(est, path: Path) -> None:
    with atomic_path(path) as tmp:
        torch.save({"kind": est.kind, **est.state()}, tmp)


def _gp_from_state(s: dict) -> GPEstimator:
    est = GPEstimator(s["steps"], s.get("features", FEATURES))
    est.xs, est.ys = _Scaler.__new__(_Scaler), _Scaler.__new__(_Scaler)
    (est.xs.mean, est.xs.std), (est.ys.mean, est.ys.std) = s["xs"], s["ys"]
    est._build(s["x"], s["y"])
    est.model.load_state_dict(s["model"]), est.likelihood.load_state_dict(s["likelihood"])
    est.model.eval(), est.likelihood.eval()
    est._condition(s["x"], s["y"])
    est.rho = np.asarray(s.get("rho", np.zeros(3)))
    est.noise_model = None if s.get("noise") is None else _gp_from_state(s["noise"])
    return est


def load(path: Path):
    s = torch.load(path, weights_only=False)
    if s["kind"] == "gp":
        return _gp_from_state(s)
    est = MLPEstimator(s["steps"], s["hidden"], s.get("features", FEATURES))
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
