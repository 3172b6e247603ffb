"""Where a study's and a fleet's tasks run: on Dask (``dask.distributed``), a local cluster of
worker processes on this machine's cores by default, or an existing cluster by its
scheduler's address; or, ``serial``, in this process.

The local cluster's scheduler and workers listen on 127.0.0.1 only, with no dashboard unless
asked for (then on 127.0.0.1 too); each worker has one thread and ``OMP_NUM_THREADS=1``, so
that the processes share the cores instead of each spreading over all of them. A given
scheduler is trusted: Dask's scheduler and workers exchange pickles, and a pickle can run any
code (SECURITY.md). One that does not answer within CONNECT_TIMEOUT is one line.

Tasks are submitted a window at a time (WINDOW per worker in flight), so that the client's
memory holds a few results whatever the number of tasks, and their results are given back as
they finish.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Iterator
from itertools import islice
from types import TracebackType
from typing import Any

from excavator.errors import ExcavatorError

__all__ = ["CONNECT_TIMEOUT", "Runner", "worker_setup"]

CONNECT_TIMEOUT = 10.0
"""Seconds a given scheduler has to answer."""
WINDOW = 3
"""Tasks in flight per worker."""
LOOPBACK = "127.0.0.1"


def worker_setup() -> None:
    """What every task does first on its worker: one OpenMP thread (where OpenMP has not
    started yet: a given cluster's workers are set up by their owner)."""
    os.environ.setdefault("OMP_NUM_THREADS", "1")


class Runner:
    """A context of where tasks run (module docstring): ``workers`` local worker processes
    (default: the machine's cores), or the cluster at ``scheduler``, or ``serial``."""

    def __init__(
        self,
        workers: int | None = None,
        scheduler: str | None = None,
        dashboard: bool = False,
        serial: bool = False,
    ) -> None:
        self.workers = 1 if serial else workers or os.cpu_count() or 1
        self.scheduler, self.dashboard, self.serial = scheduler, dashboard, serial
        self.client: Any = None
        self.cluster: Any = None

    def __enter__(self) -> Runner:
        if self.serial:
            return self
        import dask
        from distributed import Client, LocalCluster

        dask.config.set(
            {
                "distributed.worker.daemon": False,
                "distributed.worker.profile.enabled": False,  # its stack sampling: 20 % of a task
                # Dask's MALLOC_TRIM_THRESHOLD_ fixes glibc's mmap threshold: every array over
                # 128 kB is then mapped and unmapped, and a hydraulic variant took 18 % more CPU
                "distributed.nanny.pre-spawn-environ": {
                    "OMP_NUM_THREADS": 1,
                    "MKL_NUM_THREADS": 1,
                    "OPENBLAS_NUM_THREADS": 1,
                },
                "logging.distributed": "error",
            }
        )
        if self.scheduler is not None:
            try:
                self.client = Client(self.scheduler, timeout=CONNECT_TIMEOUT)
            except (OSError, TimeoutError, ValueError) as error:
                reason = str(error).splitlines()[0][:120] if str(error) else type(error).__name__
                raise ExcavatorError(
                    f"--scheduler {self.scheduler}: no Dask scheduler answered within "
                    f"{CONNECT_TIMEOUT:g} s ({reason})"
                ) from None
            self.workers = max(1, len(self.client.scheduler_info().get("workers", {})))
            return self
        self.cluster = LocalCluster(
            n_workers=self.workers,
            threads_per_worker=1,
            processes=True,
            host=LOOPBACK,
            dashboard_address=f"{LOOPBACK}:8787" if self.dashboard else None,
            silence_logs=50,
            env={"OMP_NUM_THREADS": "1"},
            memory_limit=0,  # no nanny polling the workers' memory: the package budgets its own
        )
        self.client = Client(self.cluster)
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        if self.client is not None:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()

    def run(self, task: Callable[..., Any], shared: Any, items: Iterable[Any]) -> Iterator[Any]:
        """``task(shared, item)`` of each item, as each finishes (in any order on Dask, in
        order when serial); ``shared`` is sent to each worker once."""
        if self.client is None:
            for item in items:
                yield task(shared, item)
            return
        from distributed import as_completed

        # a key of its own: the same study scattered again as its last copy was released hung
        sent = self.client.scatter(shared, broadcast=True, hash=False)
        pending = iter(items)
        window = as_completed()
        for item in islice(pending, WINDOW * self.workers):
            window.add(self.client.submit(task, sent, item, pure=False))
        for future in window:
            result = future.result()
            future.release()
            for item in islice(pending, 1):
                window.add(self.client.submit(task, sent, item, pure=False))
            yield result
