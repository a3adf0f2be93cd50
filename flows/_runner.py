"""The command line every flow shares: run once, or serve on a cron schedule, on a local thread
pool (the default) or on a Ray cluster (`--runner ray --address auto|HOST:PORT`; `ray start --head`
first, or `--address local` for a private cluster on this machine).

    .venv/bin/python flows/droid.py --runner ray --address auto
    PREFECT_API_URL=http://127.0.0.1:4200/api .venv/bin/python flows/droid.py --serve --cron "0 2 * * *" \\
        --runner ray --address auto
"""

from __future__ import annotations

import argparse


def task_runner(kind: str = "threads", address: str | None = None):
    """A Prefect task runner: threads in this process, or one Ray task per Prefect task."""
    if kind == "threads":
        from prefect.task_runners import ThreadPoolTaskRunner

        return ThreadPoolTaskRunner()
    if kind == "ray":
        try:
            from prefect_ray import RayTaskRunner
        except ImportError:
            raise SystemExit("--runner ray needs prefect-ray: pip install 'realgap[ray]'") from None
        if address in (None, "", "local"):  # a private cluster on this machine, on loopback
            return RayTaskRunner(init_kwargs={"_node_ip_address": "127.0.0.1", "include_dashboard": False})
        return RayTaskRunner(address=address)
    raise SystemExit(f"--runner: expected threads or ray, got {kind!r}")


def parser(doc: str, cron: str) -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--serve", action="store_true", help="serve the flow on a cron schedule")
    ap.add_argument("--cron", default=cron, help=f"cron schedule for --serve (default {cron!r})")
    ap.add_argument("--runner", choices=("threads", "ray"), default="threads",
                    help="where the flow's tasks run (default: threads in this process)")
    ap.add_argument("--address", default=None, help="Ray cluster for --runner ray: auto, HOST:PORT or local")
    return ap


def main(flow, name: str, args: argparse.Namespace, **kwargs):
    """Run `flow` once with `kwargs`, or serve it as deployment `name`, on the chosen runner."""
    f = flow.with_options(task_runner=task_runner(args.runner, args.address))
    if args.serve:
        return f.serve(name=name, cron=args.cron, parameters=kwargs or None)
    return f(**kwargs)
