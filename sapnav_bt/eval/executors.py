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
from typing import Any, Protocol, TypeVar, cast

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


@dataclass(frozen=True)
class Placement:
    """Where a Ray task ran: the node, the host, the worker process and the sapnav-bt it
    imported (its version and the folder of its ``sapnav_bt`` package)."""

    node_id: str
    host: str
    pid: int
    version: str
    package: str


def _ray_call(fn: Callable[[T], R], task: T, version: str) -> tuple[R | None, Placement]:
    """The body of every Ray task: ``fn(task)`` and where it ran.

    Runs on a cluster node, importing that node's sapnav-bt.  A node whose sapnav-bt version
    is not the driver's ``version`` does not run the task (its records could differ); the
    driver sees the mismatch in the :class:`Placement` and stops.
    """
    import socket

    import ray  # type: ignore[import-not-found,unused-ignore]

    from .._version import __version__ as node_version

    where = Placement(
        node_id=str(ray.get_runtime_context().get_node_id()),
        host=socket.gethostname(),
        pid=os.getpid(),
        version=node_version,
        package=os.path.dirname(os.path.dirname(os.path.abspath(__file__))),  # sapnav_bt/
    )
    if where.version != version:
        return None, where
    limit_threads()  # Ray sets OMP_NUM_THREADS to the task's CPUs; OpenCV / torch too
    return fn(task), where


def wait_for_head(address: str, timeout_s: float) -> None:
    """Wait until something accepts connections at a ``host:port`` or ``ray://host:port``
    address; raise :class:`SapNavError` after ``timeout_s``.

    ``ray.init`` retries an address where no head runs for minutes, logging warnings; this
    fails within ``timeout_s`` with a message that says what to check.  Addresses without a
    port (``auto``, ``local``) are left to Ray.
    """
    import socket

    target = address.removeprefix("ray://")
    host, _, port = target.rpartition(":")
    if not host or not port.isdigit():
        return
    deadline = time.monotonic() + timeout_s
    while True:
        try:
            socket.create_connection((host, int(port)), timeout=2.0).close()
            return
        except OSError as exc:
            if time.monotonic() >= deadline:
                raise SapNavError(
                    f"no Ray head answers at {address} after {timeout_s:.0f} s ({exc}): start "
                    f"one there (ray start --head --port {port}) or check --address"
                ) from exc
            time.sleep(0.5)


class RayExecutor:
    """Runs tasks as Ray tasks on a local or remote Ray cluster (extra ``dist``).

    ``address=None`` starts (or joins) a local Ray instance; ``"auto"`` joins the cluster this
    machine belongs to; ``"host:6379"`` joins the cluster of that head node; ``"ray://host:10001"``
    connects a client.  ``init_kwargs`` go to ``ray.init`` (e.g. ``num_cpus=1,
    include_dashboard=False``).  Ray is imported lazily, so the rest of the package works
    without it.

    * Each task asks for one CPU; at most ``2 ×`` the cluster's CPUs are in flight (re-read
      every ``RESIZE_S`` seconds, so nodes that join later get work), and tasks are submitted
      as earlier ones finish, so a long task list never sits in Ray's queues all at once.
    * A task lost with its worker or node (killed, out of memory, the node died) is retried
      by Ray on another node up to ``max_retries`` times, then yields ``on_error(task, exc)``;
      exceptions raised by ``fn`` itself are not retried (``run_task`` never raises).
    * Every task checks the sapnav-bt version its node imports; a node with another version
      stops the run with :class:`SapNavError` before it runs anything (install the same
      sapnav-bt on every node).
    * ``placements`` lists, in completion order, where each finished task ran; the end of
      each ``map_unordered`` logs the tasks per node.
    * ``connect_timeout_s`` bounds the wait for a ``host:port`` head (:func:`wait_for_head`).
    """

    RESIZE_S = 10.0

    def __init__(
        self,
        address: str | None = None,
        *,
        max_retries: int = 3,
        connect_timeout_s: float = 60.0,
        **init_kwargs: Any,
    ) -> None:
        try:
            import ray  # type: ignore[import-not-found,unused-ignore]
        except ImportError as exc:
            raise SapNavError(
                "the ray executor needs Ray: pip install 'sapnav-bt[dist]' "
                "(or pip install 'ray[default]')"
            ) from exc
        if max_retries < 0:
            raise SapNavError(f"max_retries must be >= 0, got {max_retries}")
        self._ray: Any = ray
        self._started = False
        self.max_retries = max_retries
        self.placements: list[Placement] = []
        if not ray.is_initialized():
            if address is not None:
                wait_for_head(address, connect_timeout_s)
            init_kwargs.setdefault("logging_level", logging.WARNING)
            ray.init(address=address, **init_kwargs)
            self._started = True

    def cluster_cpus(self) -> int:
        """The CPUs of the cluster's alive nodes now (at least 1)."""
        return max(1, int(self._ray.cluster_resources().get("CPU", 1)))

    def _in_flight_limit(self) -> int:
        return max(2, 2 * self.cluster_cpus())

    def map_unordered(
        self,
        fn: Callable[[T], R],
        tasks: Iterable[T],
        on_error: ErrorHandler[T, R] | None = None,
    ) -> Iterator[R]:
        """``fn(task)`` for each task as a Ray task, in completion order."""
        from .._version import __version__

        ray = self._ray
        remote = ray.remote(_ray_call).options(num_cpus=1, max_retries=self.max_retries)
        pending: dict[Any, T] = {}
        it = iter(tasks)
        exhausted = False
        limit, resized = self._in_flight_limit(), time.monotonic()
        first = len(self.placements)
        try:
            while True:
                if time.monotonic() - resized > self.RESIZE_S:
                    limit, resized = self._in_flight_limit(), time.monotonic()
                while not exhausted and len(pending) < limit:
                    try:
                        task = next(it)
                    except StopIteration:
                        exhausted = True
                        break
                    pending[remote.remote(fn, task, __version__)] = task
                if not pending:
                    break
                done, _ = ray.wait(list(pending), num_returns=1)
                for ref in done:
                    task = pending.pop(ref)
                    try:
                        result, where = ray.get(ref)
                    except Exception as exc:
                        if on_error is None:
                            raise
                        log.error("ray task failed: %s", exc)
                        yield on_error(task, exc)
                        continue
                    if where.version != __version__:
                        raise SapNavError(
                            f"Ray node {where.node_id[:12]} on {where.host} runs sapnav-bt "
                            f"{where.version} (from {where.package}), this driver "
                            f"{__version__}: install the same sapnav-bt version on every node"
                        )
                    self.placements.append(where)
                    yield cast(R, result)  # a node of the driver's version ran fn
        finally:
            for ref in pending:  # an interrupted run leaves no task running on the cluster
                with contextlib.suppress(Exception):
                    ray.cancel(ref, force=True)
            self._log_placements(self.placements[first:])

    @staticmethod
    def _log_placements(placements: Sequence[Placement]) -> None:
        if not placements:
            return
        per_node: dict[tuple[str, str], int] = {}
        for p in placements:
            per_node[(p.node_id, p.host)] = per_node.get((p.node_id, p.host), 0) + 1
        log.info(
            "ray: %d task(s) on %d node(s): %s",
            len(placements),
            len(per_node),
            ", ".join(f"{n[:8]} ({h}) {c}" for (n, h), c in per_node.items()),
        )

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
