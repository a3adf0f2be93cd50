"""One execution layer, two back ends: where realgap runs a batch of independent pieces of work
(the rows of a CMA-ES population, policy trainings, datasets of a fleet) it goes through an
`Executor`.

* `LocalExecutor` (the default; nothing to install or start): the caller's own threads, which is
  what a batched `mujoco.rollout` already uses, or spawned processes for work that holds the GIL
  (policy training).
* `RayExecutor`: one Ray task per chunk on a cluster (`ray start --head`, then `address: auto`
  or HOST:PORT); a chunk whose worker dies is retried on another worker, and since every piece of
  work is deterministic the retried result is bit-identical.

Code deep in the stack asks `current()` for the executor, so a command or a stage chooses one
with `use(executor)` instead of threading it through every signature:

    with exec.use(exec.from_config({"kind": "ray", "address": "auto"})):
        identify(spec, measurements)      # every population evaluation fans out over the cluster
"""

from __future__ import annotations

import contextlib
import contextvars
import functools
import os
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from typing import Any, Callable, Iterator, Sequence

KINDS = ("local", "ray")
_NONE = object()  # no shared argument


def local_cores() -> int:
    return max(1, len(os.sched_getaffinity(0)))


class LocalExecutor:
    """Runs work in this process (`map`) or in spawned processes (`map_processes`)."""

    kind = "local"
    distributed = False

    def __init__(self, workers: int | None = None):
        self.workers = max(1, int(workers or local_cores()))

    def map(self, fn: Callable, items: Sequence, *, shared=_NONE, processes: bool = False,
            num_cpus: int = 1) -> list:
        """`[fn(x) for x in items]` (or `fn(shared, x)`), in order; in spawned processes if `processes`."""
        items = list(items)
        call = fn if shared is _NONE else functools.partial(fn, shared)
        if not processes or self.workers <= 1 or len(items) <= 1:
            return [call(x) for x in items]
        with ProcessPoolExecutor(max_workers=min(self.workers, len(items)), mp_context=get_context("spawn")) as pool:
            return list(pool.map(call, items))

    def share(self, obj):
        """A handle to an object many pieces of work read (here: the object itself)."""
        return obj

    def chunks(self, n: int, threads: int = 1) -> list[slice]:
        return [slice(0, n)] if n else []

    def close(self):
        pass

    def __repr__(self):
        return f"LocalExecutor(workers={self.workers})"


class RayExecutor:
    """Ray tasks on a local or remote cluster; results come back in submission order.

    `threads_per_task` cores are reserved for each task (a chunk's `mujoco.rollout` runs on that
    many threads); a batch is split into as many chunks as the cluster has room for at once.
    `max_retries` re-runs the chunk of a dead worker elsewhere.
    """

    kind = "ray"
    distributed = True

    def __init__(self, address: str | None = "auto", threads_per_task: int = 1, max_retries: int = 3,
                 num_cpus: int | None = None, init_kwargs: dict | None = None):
        try:
            import ray
        except ImportError:  # pragma: no cover - depends on the installation
            raise RuntimeError("executor kind 'ray' needs the ray package: pip install 'realgap[ray]'") from None
        self._ray = ray
        self.threads_per_task = max(1, int(threads_per_task))
        self.max_retries = int(max_retries)
        self._owns = False
        if not ray.is_initialized():
            kw = dict(include_dashboard=False, log_to_driver=False, ignore_reinit_error=True)
            kw.update(init_kwargs or {})
            if address in (None, "", "local"):  # a private cluster on this machine, on loopback
                kw.setdefault("_node_ip_address", "127.0.0.1")
                ray.init(num_cpus=num_cpus, **kw)
            else:
                ray.init(address=address, **kw)
            self._owns = True
        self._remote: dict[Callable, Any] = {}

    @property
    def workers(self) -> int:
        cpus = int(self._ray.cluster_resources().get("CPU", 1))
        return max(1, cpus // self.threads_per_task)

    def _task(self, fn: Callable, num_cpus: int):
        key = (fn, num_cpus)
        if key not in self._remote:
            self._remote[key] = self._ray.remote(num_cpus=num_cpus, max_retries=self.max_retries,
                                                 retry_exceptions=False)(fn)
        return self._remote[key]

    def map(self, fn: Callable, items: Sequence, *, shared=_NONE, processes: bool = False,
            num_cpus: int | None = None) -> list:
        """`[fn(x) for x in items]` (or `fn(shared, x)`) as Ray tasks in worker processes, in order."""
        task = self._task(fn, num_cpus or self.threads_per_task)
        if shared is _NONE:
            return self._ray.get([task.remote(x) for x in items])
        ref = shared if isinstance(shared, self._ray.ObjectRef) else self._ray.put(shared)
        return self._ray.get([task.remote(ref, x) for x in items])

    def share(self, obj):
        """Put `obj` in the object store once (pass the handle as `map(..., shared=handle)`)."""
        return self._ray.put(obj)

    def chunks(self, n: int, threads: int | None = None) -> list[slice]:
        """Split n rows into contiguous chunks, one per task the cluster can run at once."""
        k = max(1, min(n, self.workers))
        bounds = [round(i * n / k) for i in range(k + 1)]
        return [slice(a, b) for a, b in zip(bounds[:-1], bounds[1:]) if b > a]

    def close(self):
        if self._owns and self._ray.is_initialized():
            self._ray.shutdown()
        self._owns = False

    def __repr__(self):
        return f"RayExecutor(threads_per_task={self.threads_per_task})"


def from_config(cfg: dict | None = None, address: str | None = None) -> LocalExecutor | RayExecutor:
    """The executor `params.yaml`'s `executor:` section (or `--ray ADDRESS`) asks for.

    `{kind: local, workers: N}` (the default) or `{kind: ray, address: auto|HOST:PORT|local,
    threads_per_task: 1, max_retries: 3}`; a CLI address overrides the file and implies Ray.
    """
    cfg = dict(cfg or {})
    if address:
        cfg.update(kind="ray", address=address)
    kind = cfg.pop("kind", "local")
    if kind == "local":
        unknown = set(cfg) - {"workers"}
        if unknown:
            raise ValueError(f"executor: unknown keys {sorted(unknown)} for kind 'local'; expected workers")
        return LocalExecutor(cfg.get("workers"))
    if kind == "ray":
        unknown = set(cfg) - {"address", "threads_per_task", "max_retries", "num_cpus"}
        if unknown:
            raise ValueError(f"executor: unknown keys {sorted(unknown)} for kind 'ray'; expected "
                             "address, threads_per_task, max_retries, num_cpus")
        return RayExecutor(**cfg)
    raise ValueError(f"executor.kind: expected one of {', '.join(KINDS)}, got {kind!r}")


_CURRENT: contextvars.ContextVar = contextvars.ContextVar("realgap_executor", default=None)


_DEFAULT: list = []  # the process-wide default set by `set_default` (a CLI's --ray)


def set_default(executor) -> None:
    """Make `executor` the default of this process until `clear_default()`."""
    _DEFAULT[:] = [executor]


def clear_default() -> None:
    """Close the process default set by `set_default` and fall back to a local executor."""
    while _DEFAULT:
        _DEFAULT.pop().close()


def current() -> LocalExecutor | RayExecutor:
    """The executor chosen by the innermost `use(...)`, else the process default, else a local one."""
    ex = _CURRENT.get()
    if ex is not None:
        return ex
    return _DEFAULT[0] if _DEFAULT else LocalExecutor()


@contextlib.contextmanager
def use(executor) -> Iterator:
    """Run the enclosed code with `executor` as `current()`; close it after if `close`-owned."""
    token = _CURRENT.set(executor)
    try:
        yield executor
    finally:
        _CURRENT.reset(token)
