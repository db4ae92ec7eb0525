"""Campaign trials as Ray tasks: one task per trial, on a local Ray instance or a cluster.

    arbrain eval --scene pick-place --trials 100 --ray                 # a local instance
    arbrain eval ... --ray ray://head:10001                            # an existing cluster

What a trial runs and records is exactly what `--workers` runs (`campaign.execute_trial`,
the same key, stamp and failure records); only where it runs changes. Each task runs in a
worker process that exits after it (`max_calls=1`), so no simulator client, blackboard or
module state passes from one trial to the next, as with `--workers`' spawned processes.
Records come back in the order trials finish; the store keys them, so `trials.jsonl`,
resuming and reports behave as with `--workers`.

Ray is the optional `ray` extra (`pip install 'bt_arbrain[ray]'`, in dev); it is imported
only here. On a cluster, every node needs bt_arbrain installed (the same version: records
carry the code version and a mismatch is refused on resume).
"""
from __future__ import annotations

import os
import sys
import time
from typing import Any, Callable

from .store import TrialKey

#: Seconds a task may stay pending before `wait` returns to check for a dead worker.
WAIT_S = 5.0


#: `campaign.execute_trial`'s shape: (trial function, key, stamp) -> record.
Execute = Callable[[Callable[[Any], dict[str, Any]], TrialKey, dict[str, str]], dict[str, Any]]
#: A failure record for a key whose worker died: (key, reason, wall seconds) -> record.
Failure = Callable[[TrialKey, str, float], dict[str, Any]]


def run_in_ray(keys: list[TrialKey], execute: Execute, run_trial: Callable[[Any], dict[str, Any]],
               failure: Failure, on_record: Callable[[dict[str, Any]], None],
               stamps: dict[TrialKey, dict[str, str]], address: str | None = None,
               workers: int | None = None) -> None:
    """Run `execute(run_trial, key, stamp)` for every key as a Ray task and hand each
    finished record to `on_record`. address: an existing cluster's (None or "" starts a
    local instance, with `workers` CPUs when given); a task whose worker dies becomes
    `failure(...)` with the stamp, as a dead process does."""
    import ray  # the optional ray extra: imported only for --ray

    started_here = not ray.is_initialized()
    if started_here:
        options: dict[str, Any] = {"include_dashboard": False, "logging_level": "ERROR", "log_to_driver": False}
        if address:
            options["address"] = address
        else:
            # A local instance's workers import exactly what this process imports (a
            # checkout, a snapshot on PYTHONPATH, a test's helpers), as spawned processes do.
            options["runtime_env"] = {"env_vars": {"PYTHONPATH": os.pathsep.join(p for p in sys.path if p)}}
            if workers:
                options["num_cpus"] = int(workers)
        ray.init(**options)
    task = ray.remote(num_cpus=1, max_calls=1, max_retries=0)(execute)
    pending = {task.remote(run_trial, key, stamps[key]): (key, time.monotonic()) for key in keys}
    try:
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1, timeout=WAIT_S)
            for ref in done:
                key, started = pending.pop(ref)
                try:
                    record = ray.get(ref)
                except ray.exceptions.RayError as exc:  # the worker died (a crash, a kill)
                    reason = f"error: trial worker died ({type(exc).__name__})"
                    record = {**failure(key, reason, time.monotonic() - started), **stamps[key]}
                on_record(record)
    finally:
        for ref in pending:
            ray.cancel(ref, force=True)
        if started_here:
            ray.shutdown()


__all__ = ["run_in_ray"]
