"""Where benchmark episodes run: in-process, a local process pool, or a Ray cluster.

Every executor has the same API, ``map_unordered(fn, tasks, on_error=None)``: it yields
``fn(task)`` for each task in the order they finish.  ``fn`` must be a picklable top-level
function; ``on_error(task, exc)``, when given, turns a task whose execution failed outside
``fn`` (a worker process that died, a Ray task that was lost) into a result instead of raising.

:func:`run_task` is the per-episode worker: it builds the simulator, the simulated perception
suite and the agent for one ``(variant, episode)`` pair, runs the episode and returns its
record (a JSON-ready dict).  Everything an episode does is seeded by ``episode.seed``, so a
record does not depend on the executor, the worker count or which other tasks a worker ran.
"""

from __future__ import annotations

import contextlib
import logging
import math
import multiprocessing
import os
import sys
import time
import traceback
from collections import OrderedDict
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass
from typing import Any, Protocol, TypeVar

from ..core.config import SapNavConfig
from ..core.errors import SapNavError
from ..core.types import Episode, EpisodeResult
from ..perception.factory import make_perception
from ..sim.env import SimEnv
from ..trees.agent import NavAgent
from .runner import run_episode

log = logging.getLogger(__name__)

T = TypeVar("T")
R = TypeVar("R")

ErrorHandler = Callable[[T, BaseException], R]

RECORD_SCHEMA = "sapnav-bench-record/1"


@dataclass(frozen=True)
class BenchTask:
    """One unit of work: run ``variant`` on ``episode`` with simulated perception ``profile``."""

    variant: str
    episode: Episode
    profile: str
    suite: str
    config: SapNavConfig

    @property
    def key(self) -> tuple[str, str]:
        """``(variant, episode_id)``: what identifies a result in ``results.jsonl``."""
        return (self.variant, self.episode.episode_id)


# -- the worker ------------------------------------------------------------------------------

# SimEnv caches a house's raster, nav grid and renderer; generating and rasterising a house
# costs about a second, so each process keeps the environments of its last few houses.
_ENV_CACHE: OrderedDict[tuple[str, str], SimEnv] = OrderedDict()
_ENV_CACHE_SIZE = 4


def _env_for(config: SapNavConfig, episode: Episode) -> SimEnv:
    key = (config.model_dump_json(), episode.house.key())
    env = _ENV_CACHE.get(key)
    if env is None:
        env = SimEnv(config)
        _ENV_CACHE[key] = env
        while len(_ENV_CACHE) > _ENV_CACHE_SIZE:
            _ENV_CACHE.popitem(last=False)
    else:
        _ENV_CACHE.move_to_end(key)
    return env


def clear_worker_cache() -> None:
    """Forget this process's cached environments."""
    _ENV_CACHE.clear()


def jsonable(value: Any) -> Any:
    """``value`` as strict JSON data: non-finite floats become ``None``, numpy scalars and
    arrays become Python numbers and lists, tuples become lists, other objects their ``str``."""
    if value is None or isinstance(value, (bool, str, int)):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, set, frozenset)):
        return [jsonable(v) for v in value]
    item = getattr(value, "tolist", None)  # numpy scalars and arrays
    if callable(item):
        return jsonable(item())
    return str(value)


def make_record(task: BenchTask, result: EpisodeResult) -> dict[str, Any]:
    """The ``results.jsonl`` record of a finished task."""
    record: dict[str, Any] = {
        "schema": RECORD_SCHEMA,
        "variant": task.variant,
        "profile": task.profile,
        "suite": task.suite,
    }
    record.update(jsonable(result.model_dump(mode="json")))
    return record


def error_record(task: BenchTask, message: str, wall_time_s: float = 0.0) -> dict[str, Any]:
    """The record of a task that failed outside ``run_episode`` (``failure_cause: "error"``)."""
    ep = task.episode
    result = EpisodeResult(
        episode_id=ep.episode_id,
        granularity=ep.granularity,
        instruction=ep.instruction,
        tree=task.variant,
        success=False,
        spl=0.0,
        soft_spl=0.0,
        distance_to_goal=math.inf,
        geodesic_distance=ep.geodesic_distance,
        path_length=0.0,
        steps=0,
        stop_called=False,
        failure_cause="error",
        error=message,
        wall_time_s=wall_time_s,
    )
    return make_record(task, result)


def run_task(task: BenchTask) -> dict[str, Any]:
    """Run one ``(variant, episode)`` task and return its record; never raises.

    ``run_episode`` already turns failures inside the episode into ``"error"`` results; this
    also catches failures while building the environment, perception or agent.
    """
    t0 = time.perf_counter()
    try:
        env = _env_for(task.config, task.episode)
        suite = make_perception(task.config, task.profile)
        agent = NavAgent(
            task.variant,
            suite,
            env.intrinsics,
            task.config,
            env.camera_height,
            env.depth_range,
        )
        try:
            result = run_episode(env, agent, task.episode, tree_name=task.variant)
        finally:
            agent.close()
        return make_record(task, result)
    except Exception as exc:  # a broken task must not end the benchmark
        log.error(
            "task %s/%s failed: %s\n%s",
            task.variant,
            task.episode.episode_id,
            exc,
            traceback.format_exc(),
        )
        return error_record(task, f"{type(exc).__name__}: {exc}", time.perf_counter() - t0)


# -- executors -------------------------------------------------------------------------------


class Executor(Protocol):
    """What :func:`sapnav_bt.eval.bench.run_bench` needs from an executor."""

    def map_unordered(
        self,
        fn: Callable[[T], R],
        tasks: Iterable[T],
        on_error: ErrorHandler[T, R] | None = None,
    ) -> Iterator[R]:
        """``fn(task)`` for each task, in completion order."""
        ...

    def close(self) -> None:
        """Release the executor's resources."""
        ...


# Native libraries (OpenMP, OpenBLAS, MKL, OpenCV, torch) each start a thread per core; with
# one worker process per core that oversubscribes the CPU (measured on the smoke suite, 2
# cores: 1.54x the one-worker throughput with their default threads, 1.79x with one thread).
THREAD_ENV = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMEXPR_NUM_THREADS")


def limit_threads() -> None:
    """Pool initializer: one native thread per worker process (OpenCV, torch)."""
    try:
        import cv2

        cv2.setNumThreads(1)
    except ImportError:  # pragma: no cover - opencv is a core dependency
        pass
    torch = sys.modules.get("torch")
    if torch is not None:
        torch.set_num_threads(1)


def _watch_parent(parent: int) -> None:
    """Exit this worker as soon as its parent is gone (killed, even with SIGKILL)."""
    while True:
        time.sleep(0.5)
        if os.getppid() != parent:
            os._exit(1)


def _end_workers(pids: Any) -> None:
    """SIGTERM every worker that reported its pid (an interrupted bench stops them now)."""
    import signal

    while not pids.empty():
        pid = int(pids.get())
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.kill(pid, signal.SIGTERM)


def init_worker(pids: Any = None) -> None:
    """Pool initializer: one native thread per worker, a watchdog that ends the worker when
    the bench process dies, and the worker's pid reported to the parent (so an interrupted
    bench can end its workers at once instead of leaving them running)."""
    import threading

    limit_threads()
    threading.Thread(target=_watch_parent, args=(os.getppid(),), daemon=True).start()
    if pids is not None:
        pids.put(os.getpid())


class LocalExecutor:
    """Runs tasks in-process (``workers=1``) or in a ``spawn`` process pool (``workers>1``).

    ``spawn`` is used on every platform: worker processes start clean (no inherited threads,
    blackboards or caches), as they do on macOS and Windows.  Tasks are submitted lazily, at
    most ``2 × workers`` in flight, so long task lists do not all sit in the pool's queue.
    Worker processes run one native thread each (``THREAD_ENV`` variables the user has not set
    are set to 1 while the pool starts them, and :func:`limit_threads` runs in each).
    """

    def __init__(self, workers: int = 1) -> None:
        if workers < 1:
            raise SapNavError(f"workers must be >= 1, got {workers}")
        self.workers = workers

    def map_unordered(
        self,
        fn: Callable[[T], R],
        tasks: Iterable[T],
        on_error: ErrorHandler[T, R] | None = None,
    ) -> Iterator[R]:
        """``fn(task)`` for each task, in completion order."""
        if self.workers == 1:
            for task in tasks:
                try:
                    yield fn(task)
                except Exception as exc:
                    if on_error is None:
                        raise
                    yield on_error(task, exc)
            return
        ctx = multiprocessing.get_context("spawn")
        added = [k for k in THREAD_ENV if k not in os.environ]
        os.environ.update({k: "1" for k in added})  # inherited by the spawned workers
        pids = ctx.SimpleQueue()
        pool = ProcessPoolExecutor(
            max_workers=self.workers, mp_context=ctx, initializer=init_worker, initargs=(pids,)
        )
        try:
            yield from self._run_pool(pool, fn, tasks, on_error)
        except BaseException:  # Ctrl-C, SIGTERM (raised as KeyboardInterrupt), a closed loop
            _end_workers(pids)  # running episodes stop now, not when they end
            pool.shutdown(wait=True, cancel_futures=True)  # a broken pool starts no new worker
            raise
        else:
            pool.shutdown(wait=True)
        finally:
            for k in added:
                os.environ.pop(k, None)

    def _run_pool(
        self,
        pool: ProcessPoolExecutor,
        fn: Callable[[T], R],
        tasks: Iterable[T],
        on_error: ErrorHandler[T, R] | None,
    ) -> Iterator[R]:
        """Submit lazily (at most ``2 × workers`` in flight); yield in completion order."""
        pending: dict[Future[R], T] = {}
        it = iter(tasks)
        exhausted = False
        while True:
            while not exhausted and len(pending) < 2 * self.workers:
                try:
                    task = next(it)
                except StopIteration:
                    exhausted = True
                    break
                pending[pool.submit(fn, task)] = task
            if not pending:
                return
            done, _ = wait(pending, return_when=FIRST_COMPLETED)
            for fut in done:
                task = pending.pop(fut)
                try:
                    yield fut.result()
                except Exception as exc:
                    if on_error is None:
                        raise
                    log.error("worker failed on a task: %s", exc)
                    yield on_error(task, exc)

    def close(self) -> None:
        """Nothing to release (the pool lives only inside ``map_unordered``)."""


class RayExecutor:
    """Runs tasks as Ray tasks on a local or remote Ray cluster (extra ``dist``).

    ``address=None`` starts (or joins) a local Ray instance; ``"auto"`` joins the cluster this
    machine belongs to; ``"ray://host:10001"`` connects a client.  ``init_kwargs`` go to
    ``ray.init`` (e.g. ``num_cpus=1, include_dashboard=False``).  Ray is imported lazily, so the
    rest of the package works without it.
    """

    def __init__(self, address: str | None = None, **init_kwargs: Any) -> None:
        try:
            import ray  # type: ignore[import-not-found,unused-ignore]
        except ImportError as exc:
            raise SapNavError(
                "the ray executor needs Ray: pip install 'sapnav-bt[dist]' "
                "(or pip install 'ray[default]')"
            ) from exc
        self._ray: Any = ray
        self._started = False
        if not ray.is_initialized():
            ray.init(address=address, **init_kwargs)
            self._started = True

    def map_unordered(
        self,
        fn: Callable[[T], R],
        tasks: Iterable[T],
        on_error: ErrorHandler[T, R] | None = None,
    ) -> Iterator[R]:
        """``fn(task)`` for each task as a Ray task, in completion order."""
        ray = self._ray
        remote = ray.remote(fn)
        refs: dict[Any, T] = {remote.remote(task): task for task in tasks}
        while refs:
            done, _ = ray.wait(list(refs), num_returns=1)
            for ref in done:
                task = refs.pop(ref)
                try:
                    yield ray.get(ref)
                except Exception as exc:
                    if on_error is None:
                        raise
                    log.error("ray task failed: %s", exc)
                    yield on_error(task, exc)

    def close(self) -> None:
        """Shut Ray down if this executor started it."""
        if self._started:
            self._ray.shutdown()
            self._started = False


def make_executor(kind: str = "local", workers: int = 1, address: str | None = None) -> Executor:
    """``LocalExecutor(workers)`` for ``"local"``, ``RayExecutor(address)`` for ``"ray"``."""
    if kind == "local":
        return LocalExecutor(workers)
    if kind == "ray":
        return RayExecutor(address)
    raise SapNavError(f"unknown executor {kind!r}; choose local or ray")


def bench_tasks(
    episodes: Sequence[Episode],
    variants: Sequence[str],
    profile: str,
    suite: str,
    config: SapNavConfig,
) -> list[BenchTask]:
    """One task per ``(variant, episode)``, grouped by episode so workers reuse houses.

    A variant only runs at the levels where its tree differs from ``sapnav``'s: the QSSR
    ablations build exactly SAP-Nav's tree at the scene and instance levels (no QSSR there),
    so running them again would only duplicate those episodes.
    """
    return [
        BenchTask(variant=v, episode=e, profile=profile, suite=suite, config=config)
        for e in episodes
        for v in variants
        if e.granularity.value in variant_levels(v)
    ]


QSSR_ONLY_VARIANTS = ("sapnav-no-qssr", "sapnav-s3", "sapnav-s1s2")


def variant_levels(variant: str) -> tuple[str, ...]:
    """The granularities a variant is evaluated at."""
    if variant in QSSR_ONLY_VARIANTS:
        return ("room", "region")
    return ("scene", "room", "region", "instance")
