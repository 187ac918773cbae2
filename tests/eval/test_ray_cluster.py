"""The Ray executor against a real multi-node Ray cluster on this machine.

A head node (``ray start --head --block``) and a second node (``ray start --address …
--block``) run as separate processes, each in its own session with one CPU, a small object
store, free ports and a private ``--temp-dir`` (so nothing else on the machine is touched).
``sapnav bench --executor ray --address HEAD`` must then write exactly the local executor's
records (``wall_time_s`` aside), with tasks on both nodes, importing this checkout's
``sapnav_bt``.  A third node is killed mid-run: its lost task is retried elsewhere
(``max_retries=3``) or becomes an error record (``max_retries=0``); the run never crashes.
A driver whose sapnav-bt version differs from the nodes' stops with a clear error.

Starting the nodes takes 10-20 s on the 2-core development machine and the module about two
minutes, so the cluster tests are marked ``slow`` (``python -m pytest -m slow
tests/eval/test_ray_cluster.py``).  Every node is stopped in a fixture teardown (SIGTERM to
its ``ray start --block`` process, which drains and stops the node; SIGKILL to what is left
of its session after a grace period), never with ``ray stop``, which would stop every Ray
node of this user on the machine.
"""

from __future__ import annotations

import contextlib
import importlib.util
import json
import logging
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from sapnav_bt.core.errors import SapNavError
from sapnav_bt.core.types import Episode
from sapnav_bt.eval.bench import read_results, run_bench
from sapnav_bt.eval.suites import get_suite, suite_episodes

pytestmark = pytest.mark.skipif(
    importlib.util.find_spec("ray") is None, reason="ray (extra 'dist') is not installed"
)

log = logging.getLogger(__name__)

ROOT = Path(__file__).resolve().parents[2]
RAY = Path(sys.executable).with_name("ray")
SMOKE = get_suite("smoke")
CFG = SMOKE.config()
SUITE = f"{SMOKE.name}@v{SMOKE.version}"
START_TIMEOUT_S = 180.0  # ray start on a loaded 2-core machine has taken up to ~60 s
OBJECT_STORE_BYTES = 100_000_000


def _free_port() -> int:
    """A TCP port free now, from the OS's ephemeral range (outside Ray's worker ports)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


class RayNode:
    """One ``ray start --block`` process (a Ray node) and everything it starts, in a session of
    its own."""

    def __init__(self, name: str, args: list[str], temp_dir: Path) -> None:
        self.name = name
        self.log_path = temp_dir / f"{name}.log"
        env = dict(os.environ)
        # the node's workers import this checkout's sapnav_bt, not another installed copy
        env["PYTHONPATH"] = os.pathsep.join(p for p in (str(ROOT), env.get("PYTHONPATH", "")) if p)
        env["RAY_USAGE_STATS_ENABLED"] = "0"
        cmd = [
            str(RAY),
            "start",
            "--block",
            "--num-cpus",
            "1",
            "--object-store-memory",
            str(OBJECT_STORE_BYTES),
            "--dashboard-agent-listen-port",
            str(_free_port()),
            "--disable-usage-stats",
            *args,
        ]
        with self.log_path.open("wb") as fh:
            self.proc = subprocess.Popen(
                cmd, stdout=fh, stderr=subprocess.STDOUT, env=env, start_new_session=True
            )
        self.sid = self.proc.pid  # start_new_session: the process leads its own session

    def log_tail(self, lines: int = 30) -> str:
        """The last lines of the node's ``ray start`` output (for failure messages)."""
        try:
            text = self.log_path.read_text(errors="replace")
        except OSError:
            return "(no log)"
        return "\n".join(text.splitlines()[-lines:])

    def processes(self) -> list[tuple[int, str]]:
        """``(pid, command line)`` of every live process of the node: its session (Ray puts
        each worker in a process group of its own, but they stay in the session)."""
        found: list[tuple[int, str]] = []
        for entry in Path("/proc").iterdir():
            if not entry.name.isdigit():
                continue
            try:
                if os.getsid(int(entry.name)) != self.sid:
                    continue
                cmdline = (entry / "cmdline").read_bytes().replace(b"\0", b" ")
            except (OSError, ProcessLookupError):
                continue
            found.append((int(entry.name), cmdline.decode(errors="replace").strip()))
        return found

    def kill(self) -> None:
        """SIGKILL every process of the node at once (a machine that dies)."""
        for pid, _ in self.processes():
            with contextlib.suppress(ProcessLookupError, PermissionError):
                os.kill(pid, signal.SIGKILL)
        with contextlib.suppress(subprocess.TimeoutExpired):
            self.proc.wait(timeout=10)

    def stop(self, grace_s: float = 40.0) -> None:
        """SIGTERM ``ray start --block`` (it drains and stops the node), then SIGKILL what is
        left of its session, so nothing of the node outlives the test even when stopping
        fails."""
        if self.proc.poll() is None:
            with contextlib.suppress(ProcessLookupError):
                self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=grace_s)
            except subprocess.TimeoutExpired:
                log.warning("ray node %s did not stop in %.0f s; killing it", self.name, grace_s)
        deadline = time.monotonic() + 5.0
        while self.processes() and time.monotonic() < deadline:
            time.sleep(0.2)
        self.kill()  # whatever is left of the node's session


def _alive_nodes(
    address: str, expected: int, nodes: list[RayNode], resource: str | None = None
) -> list[str]:
    """Connect to ``address`` until ``expected`` nodes are alive, one of them with the custom
    ``resource`` when it is given; the alive nodes' ids (with ``resource``: that node's)."""
    import ray

    from sapnav_bt.eval.executors import wait_for_head

    deadline = time.monotonic() + START_TIMEOUT_S

    def fail(why: str) -> None:
        tails = "\n".join(f"--- {n.name} ({n.log_path}):\n{n.log_tail()}" for n in nodes)
        pytest.fail(f"Ray cluster at {address}: {why}\n{tails}")

    for n in nodes:
        if n.proc.poll() is not None:
            fail(f"ray start for {n.name} exited with status {n.proc.returncode}")
    try:
        wait_for_head(address, START_TIMEOUT_S)
    except SapNavError as exc:
        fail(str(exc))
    if ray.is_initialized():
        ray.shutdown()
    ray.init(address=address, logging_level=logging.WARNING)
    try:
        while True:
            alive = [n for n in ray.nodes() if n["Alive"]]
            tagged = [str(n["NodeID"]) for n in alive if resource in n.get("Resources", {})]
            if len(alive) >= expected and (resource is None or tagged):
                return tagged if resource is not None else [str(n["NodeID"]) for n in alive]
            dead = [n for n in nodes if n.proc.poll() is not None]
            if dead:
                fail(f"{dead[0].name} exited with status {dead[0].proc.returncode}")
            if time.monotonic() > deadline:
                fail(f"{len(alive)} of {expected} nodes alive after {START_TIMEOUT_S:.0f} s")
            time.sleep(0.5)
    finally:
        ray.shutdown()


class Cluster:
    """A running head node and the nodes joined to it."""

    def __init__(self, temp_dir: Path) -> None:
        self.temp_dir = temp_dir
        self.port = _free_port()
        self.address = f"127.0.0.1:{self.port}"
        self.nodes: list[RayNode] = []

    def start_head(self) -> RayNode:
        head = RayNode(
            "head",
            [
                "--head",
                "--node-ip-address",
                "127.0.0.1",
                "--port",
                str(self.port),
                "--include-dashboard=false",
                "--dashboard-port",
                str(_free_port()),
                "--ray-client-server-port",
                str(_free_port()),
                "--temp-dir",
                str(self.temp_dir),
            ],
            self.temp_dir,
        )
        self.nodes.append(head)
        return head

    def add_node(self, name: str) -> RayNode:
        """Start a node that joins the head; it offers the custom resource ``name``."""
        node = RayNode(
            name,
            [
                "--address",
                self.address,
                "--node-ip-address",
                "127.0.0.1",
                "--resources",
                json.dumps({name: 1}),
            ],
            self.temp_dir,
        )
        self.nodes.append(node)
        return node

    def stop(self) -> None:
        for node in reversed(self.nodes):
            node.stop()


@pytest.fixture(scope="module")
def cluster() -> Iterator[tuple[Cluster, list[str]]]:
    """A head node and a second node, one CPU each; yields the cluster and its node ids."""
    base = Path(tempfile.gettempdir()) / "ray-wt"
    base.mkdir(exist_ok=True)
    # short: Ray's socket paths under it must stay within the 107-byte Unix socket limit
    temp_dir = Path(tempfile.mkdtemp(prefix="t", dir=base))
    c = Cluster(temp_dir)
    try:
        c.start_head()
        c.add_node("worker")
        ids = _alive_nodes(c.address, 2, c.nodes)
        yield c, ids
    finally:
        c.stop()
        shutil.rmtree(temp_dir, ignore_errors=True)  # Ray's session folder and the node logs


@pytest.fixture(scope="module")
def smoke_episodes(tmp_path_factory: pytest.TempPathFactory) -> list[Episode]:
    return suite_episodes(SMOKE, tmp_path_factory.mktemp("smoke"))


@pytest.fixture(scope="module")
def local_records(
    smoke_episodes: list[Episode], tmp_path_factory: pytest.TempPathFactory
) -> dict[tuple[str, str], str]:
    """The local executor's records of the smoke suite, ``vlfm`` and ``sapnav``."""
    res = run_bench(
        smoke_episodes,
        ["vlfm", "sapnav"],
        "realistic",
        tmp_path_factory.mktemp("local"),
        config=CFG,
        suite=SUITE,
        quiet=True,
        plots=False,
    )
    records, _ = read_results(res.results_path)
    return _comparable(records)


def _comparable(records: list[dict[str, Any]]) -> dict[tuple[str, str], str]:
    """Each record without ``wall_time_s``, as canonical JSON, by (variant, episode_id)."""
    return {
        (r["variant"], r["episode_id"]): json.dumps(
            {k: v for k, v in r.items() if k != "wall_time_s"}, sort_keys=True
        )
        for r in records
    }


def _same_fields(got: dict[tuple[str, str], str], want: dict[tuple[str, str], str]) -> None:
    """Field by field, so a failure names the record and the field that differ."""
    assert sorted(got) == sorted(want)
    for key in want:
        a, b = json.loads(got[key]), json.loads(want[key])
        diff = {k: (a.get(k), b.get(k)) for k in set(a) | set(b) if a.get(k) != b.get(k)}
        assert not diff, f"{key}: ray vs local differ in {diff}"


@pytest.mark.slow
def test_cli_bench_on_a_two_node_cluster_matches_local(
    cluster: tuple[Cluster, list[str]],
    local_records: dict[tuple[str, str], str],
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from sapnav_bt.cli import main
    from sapnav_bt.eval import bench
    from sapnav_bt.eval.executors import Executor, RayExecutor

    c, node_ids = cluster
    made: list[Executor] = []
    make = bench.make_executor

    def recording_make_executor(kind: str, workers: int, address: str | None) -> Executor:
        exe = make(kind, workers, address)
        made.append(exe)
        return exe

    monkeypatch.setattr(bench, "make_executor", recording_make_executor)
    out = tmp_path / "ray"
    argv = ["bench", "--suite", "smoke", "--variants", "vlfm,sapnav", "--executor", "ray"]
    assert main([*argv, "--address", c.address, "--out", str(out), "--quiet"]) == 0

    records, bad = read_results(out / "results.jsonl")
    assert bad == 0
    _same_fields(_comparable(records), local_records)
    (exe,) = made
    assert isinstance(exe, RayExecutor)
    assert len(exe.placements) == len(local_records)
    assert {p.node_id for p in exe.placements} == set(node_ids), "tasks ran on one node only"
    assert {p.package for p in exe.placements} == {str(ROOT / "sapnav_bt")}
    summary = json.loads((out / "summary.json").read_text())
    assert summary["meta"]["executor"] == "ray"


@pytest.mark.slow
@pytest.mark.parametrize("max_retries", [3, 0])
def test_a_node_killed_mid_run_loses_no_task(
    cluster: tuple[Cluster, list[str]],
    smoke_episodes: list[Episode],
    local_records: dict[tuple[str, str], str],
    tmp_path: Path,
    max_retries: int,
) -> None:
    """Kill a third node while it runs a task: with retries Ray reruns the task on another
    node (every record equals the local one); without, the lost task becomes an error record.
    Either way the run finishes with one record per task."""
    from sapnav_bt.eval.executors import RayExecutor

    c, node_ids = cluster
    victim = c.add_node(f"victim{max_retries}")
    try:
        assert len(_alive_nodes(c.address, len(node_ids) + 1, c.nodes, victim.name)) == 1
        killed = threading.Event()
        stop = threading.Event()

        def kill_when_busy() -> None:
            """SIGKILL the victim as soon as one of its workers is running a task (Ray
            titles a worker ``ray::_ray_call`` while it executes one)."""
            while not stop.is_set():
                if any(cmd.startswith("ray::_ray_call") for _, cmd in victim.processes()):
                    victim.kill()
                    killed.set()
                    return
                time.sleep(0.05)

        exe = RayExecutor(c.address, max_retries=max_retries)
        watcher = threading.Thread(target=kill_when_busy, daemon=True)
        watcher.start()
        try:
            res = run_bench(
                smoke_episodes,
                ["vlfm"],
                "realistic",
                tmp_path / "kill",
                executor=exe,
                config=CFG,
                suite=SUITE,
                quiet=True,
                plots=False,
            )
        finally:
            stop.set()
            watcher.join(timeout=5)
            exe.close()
        assert killed.is_set(), "the victim node never ran a task"
        records, bad = read_results(res.results_path)
        want = {k: v for k, v in local_records.items() if k[0] == "vlfm"}
        assert bad == 0 and res.ran == len(want) == len(records)
        got = _comparable(records)
        assert sorted(got) == sorted(want)
        errors = {k for k, r in zip(got, records, strict=True) if r["failure_cause"] == "error"}
        _same_fields(
            {k: v for k, v in got.items() if k not in errors},
            {k: v for k, v in want.items() if k not in errors},
        )
        if max_retries:
            assert not errors, [r["error"] for r in records if r["failure_cause"] == "error"]
        else:
            assert errors, "a task was running on the killed node; it must be an error record"
            for r in records:
                if r["failure_cause"] == "error":
                    assert r["error"].startswith("worker failed:"), r["error"]
    finally:
        victim.stop()
        c.nodes.remove(victim)


@pytest.mark.slow
def test_a_node_with_another_sapnav_version_stops_the_run(
    cluster: tuple[Cluster, list[str]],
    smoke_episodes: list[Episode],
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from sapnav_bt import _version
    from sapnav_bt.eval.executors import RayExecutor

    c, _ = cluster
    exe = RayExecutor(c.address)
    monkeypatch.setattr(_version, "__version__", "0.0.0+driver")  # the nodes keep theirs
    try:
        with pytest.raises(SapNavError, match=r"install the same sapnav-bt version"):
            run_bench(
                smoke_episodes[:2],
                ["vlfm"],
                "realistic",
                tmp_path / "mismatch",
                executor=exe,
                config=CFG,
                suite=SUITE,
                quiet=True,
                plots=False,
            )
    finally:
        exe.close()
    assert not (tmp_path / "mismatch" / "results.jsonl").read_text().strip()


def test_no_head_at_the_address_fails_fast_with_a_hint() -> None:
    from sapnav_bt.eval.executors import wait_for_head

    port = _free_port()  # nothing listens there
    t0 = time.monotonic()
    with pytest.raises(SapNavError, match=rf"ray start --head --port {port}"):
        wait_for_head(f"127.0.0.1:{port}", 1.0)
    assert time.monotonic() - t0 < 10
    wait_for_head("auto", 0.0)  # no port: left to Ray
