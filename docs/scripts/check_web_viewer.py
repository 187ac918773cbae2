"""Open a recording in rerun's web viewer in headless Chromium: scrub it, screenshot it, check it.

Run from the repository root, on a machine with Chromium (Debian: ``apt-get install chromium``)::

    sapnav run --tree sapnav --house 1 --granularity region --record out/run.rrd
    .venv/bin/python docs/scripts/check_web_viewer.py out/run.rrd --out out/web

It serves the file with ``rerun FILE --serve-web`` (the web viewer over HTTP plus a gRPC relay,
both on 127.0.0.1) and drives headless Chromium over the DevTools protocol
(``--remote-debugging-pipe``: no extra Python package). Chromium draws with SwiftShader, its
software GPU, asked for explicitly (``--use-angle=swiftshader --enable-unsafe-swiftshader``):
the viewer finds no WebGPU adapter and runs on WebGL 2. The viewer is driven through its own
control API, ``window._handle.viewer_control`` (the protobuf messages of rerun's
``viewer_control.proto``, encoded here by hand). The script

1. waits until the viewer has the whole recording (its timeline reaches the file's last step),
2. moves the time cursor, paused, to ``--shots`` steps spread from the first to the last (or
   to ``--steps``) and saves a screenshot at each, ``OUT/step_<n>.png``,
3. at the last step brings every tab to the front in turn (``OUT/tabs_<k>.png``), so the
   views kept behind tabs (height map, rooms, Φ, map spec, avv, snapshots, events,
   blackboard) are drawn and report too; ``--maximize VIEW`` also shows one view alone,
4. reads the browser console (``OUT/console.txt``), the viewer's own log
   (``OUT/viewer-log.txt``) and every view's reports.

It fails (exit 1) when

* a browser console line is an error (other than ``IGNORED`` ones: the web font and example
  list the viewer fetches from the internet), or matches ``ERROR_PATTERNS`` at any level:
  "The video stream codec details of /map/occupancy changed … not supported" (the issue's
  error), the warning rerun 0.47 logs for the same thing, "Detected change of video encoding
  properties … not supported", a Rust panic, "Rerun has crashed";
* the viewer's own log has a WARN or ERROR other than ``EXPECTED_WARNINGS`` (the software
  GPU, window commands a tab cannot do, the example list);
* a view reports a warning or an error after being drawn;
* the viewer does not get the whole recording within ``--load-timeout-s``, or does not go to
  a requested step;
* a screenshot is blank (one colour covers more than ``--max-flat`` of it), or two steps'
  screenshots are identical (moving the time cursor changed nothing);
* ``--reference PNG`` is given and the last step's screenshot differs from it by more than
  ``--max-diff`` (mean absolute difference per channel, 0-255, after resizing to its size).

First run 2026-12-20 (Debian 12, Chromium 150, rerun-sdk 0.47.0); what it showed, and how long
it takes, is in docs/watching.md ("Checking a recording in a real browser").
``tests/viz/test_web_viewer.py`` runs it (``-m slow``). The viewer-control field numbers are
rerun-sdk 0.47's (read from the descriptors in its Python bindings); rerun calls that API
unstable, so another version may need new numbers here: the script then fails on the first
request, naming it.
"""

from __future__ import annotations

import argparse
import base64
import contextlib
import fcntl
import json
import logging
import os
import re
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from itertools import pairwise
from pathlib import Path
from typing import Any
from urllib.parse import quote

import cv2
import numpy as np
import numpy.typing as npt

log = logging.getLogger("check_web_viewer")

#: Messages that mean the viewer could not show part of the recording, at any log level.
ERROR_PATTERNS = (
    r"video stream codec details .* changed",
    r"change of video encoding properties",
    r"panicked at",
    r"Rerun has crashed",
)
#: Errors that say nothing about the recording: the viewer fetches a web font and its example
#: list from the internet, which a closed network refuses.
IGNORED = (
    r"fonts\.googleapis\.com",
    r"fonts\.gstatic\.com",
    r"app\.rerun\.io/version/.*/examples_manifest\.json",
    r"Failed to load examples",
)
#: Viewer warnings that say nothing about the recording (the software GPU, window commands a
#: browser tab cannot do, the example list the viewer fetches from the internet). Any other
#: WARN or ERROR in the viewer's own log fails the check.
EXPECTED_WARNINGS = (
    r"Software rasterizer detected",
    r"Unhandled egui viewport command",
    r"Failed to load examples",
)
BROWSERS = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable", "chrome")
#: Headless Chromium on a closed network with a software GPU. Without the background-service
#: flags it tries to reach Google's servers; ``--disable-gpu`` alone still ends in SwiftShader,
#: through a deprecated automatic fallback, so it is asked for explicitly.
CHROMIUM_FLAGS = (
    "--headless",
    "--no-sandbox",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-default-apps",
    "--mute-audio",
)


class CheckError(Exception):
    """Something in the browser session failed: a check failure that ends the session."""


def find_browser(given: str | None) -> str:
    """The Chromium binary: ``given``, else the first of ``BROWSERS`` on the PATH."""
    for name in (given,) if given else BROWSERS:
        path = shutil.which(name) if name else None
        if path:
            return path
    raise SystemExit(
        f"no Chromium found (tried {', '.join((given,) if given else BROWSERS)}); "
        "install one or pass --browser PATH"
    )


# --- protobuf, by hand (the few viewer_control.proto messages used here) ----------------------


def _varint(n: int) -> bytes:
    out = bytearray()
    while True:
        b, n = n & 0x7F, n >> 7
        out.append(b | (0x80 if n else 0))
        if not n:
            return bytes(out)


def pb_bytes(num: int, payload: bytes) -> bytes:
    """A length-delimited field (a string or a message)."""
    return _varint(num << 3 | 2) + _varint(len(payload)) + payload


def pb_int(num: int, value: int) -> bytes:
    """A varint field (an integer, a bool or an enum)."""
    return _varint(num << 3) + _varint(value & (2**64 - 1))


def pb_parse(buf: bytes) -> dict[int, list[Any]]:
    """One message's fields, by number: varints as ``int``, length-delimited ones as ``bytes``."""
    out: dict[int, list[Any]] = {}
    i = 0

    def varint() -> int:
        nonlocal i
        v = shift = 0
        while True:
            b = buf[i]
            i += 1
            v |= (b & 0x7F) << shift
            shift += 7
            if not b & 0x80:
                return v

    while i < len(buf):
        key = varint()
        num, wire = key >> 3, key & 7
        if wire == 0:
            out.setdefault(num, []).append(varint())
        elif wire == 2:
            n = varint()
            out.setdefault(num, []).append(bytes(buf[i : i + n]))
            i += n
        elif wire in (1, 5):
            n = 8 if wire == 1 else 4
            out.setdefault(num, []).append(bytes(buf[i : i + n]))
            i += n
        else:
            raise ValueError(f"protobuf wire type {wire} not handled")
    return out


def _str(msg: dict[int, list[Any]], num: int) -> str:
    return bytes(msg.get(num, [b""])[-1]).decode("utf-8", "replace")


def _int(msg: dict[int, list[Any]], num: int) -> int:
    v = int(msg.get(num, [0])[-1])
    return v - 2**64 if v >= 2**63 else v


def _sub(msg: dict[int, list[Any]], num: int) -> dict[int, list[Any]]:
    return pb_parse(msg[num][-1]) if num in msg else {}


# ViewerControlRequest / ViewerControlResponse: the oneof's field numbers
GET_LOGS, GET_STATE, SET_TIME_CURSOR, GET_BLUEPRINT, SET_BLUEPRINT = 2, 3, 6, 12, 14
PLAY_STATE_PAUSED, BLUEPRINT_UPDATE_MODE_PARTIAL = 1, 2


@dataclass
class View:
    """One view of the viewer's blueprint (``ViewerView``)."""

    view_id: str
    kind: str
    name: str
    origin: str
    visible: bool
    reports: list[str]


@dataclass
class State:
    """What ``GetStateResponse`` says, for the active recording."""

    version: str
    ranges: dict[str, tuple[int, int]]  # timeline -> (first, last)
    cursor: tuple[str, int] | None  # (timeline, time)
    views: list[View]


def parse_state(buf: bytes) -> State:
    """Decode a ``GetStateResponse`` (the active recording's timelines and cursor, the views)."""
    msg = pb_parse(buf)
    active = _str(msg, 2)
    ranges: dict[str, tuple[int, int]] = {}
    cursor: tuple[str, int] | None = None
    for raw in msg.get(3, []):
        rec = pb_parse(raw)
        if active and _str(rec, 1) != active:
            continue
        for tl_raw in rec.get(2, []):
            tl = pb_parse(tl_raw)
            if 3 in tl:
                rng = _sub(tl, 3)
                ranges[_str(_sub(tl, 1), 1)] = (_int(rng, 1), _int(rng, 2))
        cur = _sub(rec, 3)
        if cur:
            cursor = (_str(_sub(cur, 1), 1), _int(_sub(cur, 3), 1))
    views = []
    for raw in msg.get(5, []):
        v = pb_parse(raw)
        reports = [
            f"{_str(r, 1)}: {_str(r, 2)} {_str(r, 3)}".strip()
            for r in (pb_parse(x) for x in v.get(6, []))
        ]
        views.append(
            View(_str(v, 1), _str(v, 2), _str(v, 3), _str(v, 4), bool(_int(v, 5)), reports)
        )
    return State(_str(msg, 6), ranges, cursor, views)


# --- Chromium over the DevTools protocol ------------------------------------------------------


@dataclass
class Console:
    """Browser console and log lines, in order."""

    lines: list[tuple[str, str]] = field(default_factory=list)  # (level, text)

    def add(self, event: dict[str, Any]) -> None:
        """Keep a ``Runtime.consoleAPICalled``, ``Log.entryAdded`` or exception event."""
        method, p = event.get("method"), event.get("params", {})
        if method == "Runtime.consoleAPICalled":
            text = " ".join(str(a.get("value", a.get("description", ""))) for a in p["args"])
            self.lines.append((str(p["type"]), text))
        elif method == "Log.entryAdded":
            e = p["entry"]
            self.lines.append((str(e["level"]), f"{e['text']} {e.get('url', '')}".strip()))
        elif method == "Runtime.exceptionThrown":
            d = p["exceptionDetails"]
            self.lines.append(("error", str(d.get("exception", {}).get("description", d["text"]))))


class Browser:
    """Headless Chromium with one page, driven over ``--remote-debugging-pipe`` (fds 3 and 4)."""

    def __init__(self, binary: str, width: int, height: int, log_path: Path) -> None:
        self.profile = tempfile.mkdtemp(prefix="chromium-profile-")
        to_r, to_w = os.pipe()  # we write, Chromium reads on fd 3
        from_r, from_w = os.pipe()  # Chromium writes on fd 4, we read
        # copies above 4, so that the child's dup2 onto 3 and 4 cannot clobber one of them
        hi_r = fcntl.fcntl(to_r, fcntl.F_DUPFD_CLOEXEC, 5)
        hi_w = fcntl.fcntl(from_w, fcntl.F_DUPFD_CLOEXEC, 5)

        def child_fds() -> None:
            os.dup2(hi_r, 3)
            os.dup2(hi_w, 4)

        args = [binary, *CHROMIUM_FLAGS, "--remote-debugging-pipe"]
        args += [f"--user-data-dir={self.profile}", f"--window-size={width},{height}"]
        self._log = log_path.open("w")
        self.proc = subprocess.Popen(
            [*args, "about:blank"],
            preexec_fn=child_fds,  # only dup2 before exec: safe in the forked child
            close_fds=False,  # (pass_fds cannot name the child's 3 and 4; ours are CLOEXEC)
            stdin=subprocess.DEVNULL,
            stdout=self._log,
            stderr=subprocess.STDOUT,
            start_new_session=True,
        )
        for fd in (to_r, from_w, hi_r, hi_w):
            os.close(fd)
        self._w, self._r = to_w, from_r
        self._buf = b""
        self._id = 0
        self.console = Console()
        self.session = ""
        try:
            target = self.call("Target.createTarget", {"url": "about:blank"})["targetId"]
            attach = {"targetId": target, "flatten": True}
            self.session = self.call("Target.attachToTarget", attach)["sessionId"]
            for domain in ("Runtime", "Log", "Page"):
                self.call(f"{domain}.enable", session=True)
            metrics = {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False}
            self.call("Emulation.setDeviceMetricsOverride", metrics, session=True)
        except BaseException:
            self.close()
            raise

    def _read(self, timeout_s: float) -> dict[str, Any] | None:
        deadline = time.monotonic() + timeout_s
        while b"\0" not in self._buf:
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([self._r], [], [], left)[0]:
                return None
            data = os.read(self._r, 1 << 20)
            if not data:
                with contextlib.suppress(subprocess.TimeoutExpired):
                    self.proc.wait(timeout=5)
                raise CheckError(
                    f"Chromium closed its DevTools pipe (exit status {self.proc.returncode}); "
                    "see chromium.log"
                )
            self._buf += data
        msg, self._buf = self._buf.split(b"\0", 1)
        out: dict[str, Any] = json.loads(msg)
        return out

    def call(
        self,
        method: str,
        params: dict[str, Any] | None = None,
        *,
        session: bool = False,
        timeout_s: float = 120.0,
    ) -> dict[str, Any]:
        """Send one DevTools command and return its result (events meanwhile go to ``console``)."""
        self._id += 1
        msg: dict[str, Any] = {"id": self._id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = self.session
        os.write(self._w, json.dumps(msg).encode() + b"\0")
        deadline = time.monotonic() + timeout_s
        while True:
            reply = self._read(deadline - time.monotonic())
            if reply is None:
                raise CheckError(f"Chromium did not answer {method} within {timeout_s:.0f} s")
            if reply.get("id") == self._id:
                if "error" in reply:
                    raise CheckError(f"{method}: {reply['error']}")
                result: dict[str, Any] = reply.get("result", {})
                return result
            self.console.add(reply)

    def pump(self, seconds: float) -> None:
        """Let the page run for ``seconds``, collecting its console events."""
        deadline = time.monotonic() + seconds
        while (event := self._read(deadline - time.monotonic())) is not None:
            self.console.add(event)

    def evaluate(self, expression: str, timeout_s: float = 120.0) -> Any:
        """Evaluate JavaScript in the page, awaiting a promise; RuntimeError if it threw."""
        params = {"expression": expression, "awaitPromise": True, "returnByValue": True}
        res = self.call("Runtime.evaluate", params, session=True, timeout_s=timeout_s)
        if "exceptionDetails" in res:
            d = res["exceptionDetails"]
            raise RuntimeError(str(d.get("exception", {}).get("description", d.get("text"))))
        return res["result"].get("value")

    def screenshot(self, path: Path) -> npt.NDArray[np.uint8]:
        """Save the page as a PNG and return it (BGR)."""
        params = {"format": "png", "optimizeForSpeed": True}
        data = base64.b64decode(self.call("Page.captureScreenshot", params, session=True)["data"])
        path.write_bytes(data)
        img = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_COLOR)
        return np.asarray(img, dtype=np.uint8)

    def close(self) -> None:
        """Stop Chromium and its helpers (its process group), remove its profile."""
        for sig in (signal.SIGTERM, signal.SIGKILL):
            with contextlib.suppress(ProcessLookupError):  # the group is gone already
                os.killpg(self.proc.pid, sig)
            with contextlib.suppress(subprocess.TimeoutExpired):
                self.proc.wait(timeout=10)
        for fd in (self._w, self._r):
            os.close(fd)
        self._log.close()
        shutil.rmtree(self.profile, ignore_errors=True)


class Viewer:
    """The web viewer in ``browser``, through ``window._handle.viewer_control``."""

    def __init__(self, browser: Browser) -> None:
        self.browser = browser

    def control(self, op: int, body: bytes, timeout_s: float = 120.0) -> dict[int, list[Any]]:
        """One ViewerControlRequest (``op`` = its oneof field); the response's body, parsed."""
        req = base64.b64encode(pb_bytes(op, body)).decode()
        js = (
            "(async () => { const r = await window._handle.viewer_control("
            f"Uint8Array.from(atob('{req}'), c => c.charCodeAt(0)));"
            " let s = ''; for (const b of r) s += String.fromCharCode(b); return btoa(s); })()"
        )
        try:
            out = base64.b64decode(self.browser.evaluate(js, timeout_s))
        except RuntimeError as e:
            raise CheckError(
                f"viewer control request {op} failed: {str(e).splitlines()[0]}"
            ) from None
        resp = pb_parse(out)
        if op not in resp:
            raise CheckError(f"viewer control request {op}: unexpected answer {sorted(resp)}")
        return pb_parse(resp[op][-1])

    def state(self) -> State:
        """The viewer's state (GetState)."""
        js = (
            "(() => { const r = window._handle.viewer_state(); let s = '';"
            " for (const b of r) s += String.fromCharCode(b); return btoa(s); })()"
        )
        return parse_state(base64.b64decode(self.browser.evaluate(js)))

    def set_time(self, timeline: str, t: int) -> None:
        """Move the time cursor to ``t`` on ``timeline`` and pause (SetTimeCursor)."""
        body = pb_bytes(2, pb_bytes(1, timeline.encode())) + pb_bytes(3, pb_int(1, t))
        self.control(SET_TIME_CURSOR, body + pb_int(5, PLAY_STATE_PAUSED))

    def set_blueprint(self, doc: dict[str, Any]) -> None:
        """Change part of the active blueprint (SetBlueprint, partial), as GetBlueprint's JSON."""
        body = pb_bytes(2, json.dumps(doc).encode()) + pb_int(5, BLUEPRINT_UPDATE_MODE_PARTIAL)
        self.control(SET_BLUEPRINT, body)

    def maximize(self, view_id: str | None) -> None:
        """Show one view alone (``None``: the whole layout again)."""
        self.set_blueprint({"/viewport": {"ViewportBlueprint": {"maximized": view_id}}})

    def settle(self, seconds: float) -> None:
        """Let the page run ``seconds``, then wait for two more painted frames."""
        self.browser.pump(seconds)
        self.frames(2)

    def logs(self) -> list[tuple[str, str]]:
        """The viewer's buffered log entries (GetLogs): ``(level, "target: message")``."""
        out = []
        for raw in self.control(GET_LOGS, b"").get(1, []):
            e = pb_parse(raw)
            out.append((_str(e, 2), f"{_str(e, 3)}: {_str(e, 4)}"))
        return out

    def frames(self, n: int = 3) -> None:
        """Wait until the page has painted ``n`` more frames."""
        js = (
            f"new Promise(done => {{ let k = {n}; const f = () => "
            "(--k > 0 ? requestAnimationFrame(f) : done(true)); requestAnimationFrame(f); })"
        )
        self.browser.evaluate(js)


# --- the recording and the checks --------------------------------------------------------------


def step_range(rrd: Path, timeline: str) -> tuple[int, int]:
    """The first and last ``timeline`` value in the file (read with rerun's RrdReader)."""
    from rerun.chunk import RrdReader

    lo, hi = None, None
    for chunk in RrdReader(rrd).stream():
        if chunk.is_static or timeline not in chunk.timeline_names:
            continue
        values = [int(v) for v in chunk.to_record_batch().column(timeline).to_pylist()]
        lo = min(values) if lo is None else min(lo, *values)
        hi = max(values) if hi is None else max(hi, *values)
    if lo is None or hi is None:
        raise SystemExit(f"{rrd}: no data on the {timeline!r} timeline")
    return lo, hi


def spread(lo: int, hi: int, n: int) -> list[int]:
    """``n`` (at least 2) integers from ``lo`` to ``hi``, evenly spread, without repeats."""
    return sorted({round(lo + (hi - lo) * k / max(n - 1, 1)) for k in range(max(n, 2))})


def bad_lines(lines: Iterable[tuple[str, str]]) -> Iterator[str]:
    """Lines that are errors (not ``IGNORED``) or match ``ERROR_PATTERNS`` at any level."""
    pats = [re.compile(p) for p in ERROR_PATTERNS]
    ignored = [re.compile(p) for p in IGNORED]
    for level, text in lines:
        is_error = level.lower() in ("error", "assert")
        if any(p.search(text) for p in pats) or (
            is_error and not any(p.search(text) for p in ignored)
        ):
            yield f"{level}: {text}"


def viewer_warnings(entries: Iterable[tuple[str, str]]) -> Iterator[str]:
    """The viewer's own WARN / ERROR log entries, but ``EXPECTED_WARNINGS``."""
    expected = [re.compile(p) for p in EXPECTED_WARNINGS]
    for level, text in entries:
        if level.upper() in ("WARN", "ERROR") and not any(p.search(text) for p in expected):
            yield f"{level}: {text}"


def flat_fraction(img: npt.NDArray[np.uint8]) -> float:
    """The share of pixels that have the image's most common colour."""
    flat = img.reshape(-1, img.shape[-1])
    _, counts = np.unique(flat, axis=0, return_counts=True)
    return float(counts.max()) / float(flat.shape[0])


def mean_diff(img: npt.NDArray[np.uint8], ref: npt.NDArray[np.uint8]) -> float:
    """Mean absolute per-channel difference after resizing ``img`` to ``ref``'s size."""
    resized = cv2.resize(img, (ref.shape[1], ref.shape[0]), interpolation=cv2.INTER_AREA)
    return float(np.abs(resized.astype(np.int16) - ref.astype(np.int16)).mean())


def wait_http(url: str, timeout_s: float, server: subprocess.Popen[bytes]) -> None:
    """Wait until ``url`` answers HTTP 200 (the web viewer is being served)."""
    deadline = time.monotonic() + timeout_s
    while True:
        if server.poll() is not None:
            raise SystemExit(
                f"rerun --serve-web exited ({server.returncode}); is a port in use? "
                "try --web-port / --grpc-port"
            )
        try:
            with urllib.request.urlopen(url, timeout=2) as resp:
                if resp.status == 200:
                    return
        except (urllib.error.URLError, ConnectionError, TimeoutError):
            pass
        if time.monotonic() > deadline:
            raise SystemExit(f"the web viewer did not answer at {url} within {timeout_s:.0f} s")
        time.sleep(0.5)


def stop(server: subprocess.Popen[bytes]) -> None:
    """Stop the ``rerun --serve-web`` process group (SIGTERM, then SIGKILL after 10 s)."""
    if server.poll() is not None:
        return
    os.killpg(server.pid, signal.SIGTERM)
    try:
        server.wait(timeout=10)
    except subprocess.TimeoutExpired:
        os.killpg(server.pid, signal.SIGKILL)
        server.wait(timeout=10)


def wait_loaded(viewer: Viewer, timeline: str, last: int, timeout_s: float) -> State:
    """Wait for the app to start and for ``timeline`` to reach ``last`` (the whole file)."""
    deadline = time.monotonic() + timeout_s
    while viewer.browser.evaluate("typeof window._handle") != "object":
        if time.monotonic() > deadline:
            raise CheckError(f"the web viewer did not start within {timeout_s:.0f} s")
        viewer.browser.pump(2)
    while True:
        st = viewer.state()
        got = st.ranges.get(timeline)
        if got is not None and got[1] >= last:
            return st
        if time.monotonic() > deadline:
            raise CheckError(
                f"the viewer has {timeline} {got} after {timeout_s:.0f} s, not up to {last}"
            )
        viewer.browser.pump(2)


def check(args: argparse.Namespace) -> list[str]:
    """Serve, load, scrub, screenshot and read the reports; the failures found."""
    browser_bin = find_browser(args.browser)
    rerun = args.rerun or shutil.which("rerun") or str(Path(sys.executable).with_name("rerun"))
    first, last = step_range(args.rrd, args.timeline)
    width, height = (int(v) for v in args.size.split(","))
    args.out.mkdir(parents=True, exist_ok=True)
    relay = quote(f"rerun+http://127.0.0.1:{args.grpc_port}/relay", safe="")
    url = f"http://127.0.0.1:{args.web_port}/?url={relay}"
    serve_cmd = [rerun, str(args.rrd), "--serve-web", "--web-viewer-port", str(args.web_port)]
    serve_cmd += ["--port", str(args.grpc_port)]
    failures: list[str] = []
    shots: dict[int, npt.NDArray[np.uint8]] = {}
    t0 = time.monotonic()
    # its own session: ``rerun`` is a Python wrapper around the viewer binary, and stopping
    # the session's process group stops both (and nothing else)
    with (args.out / "rerun-serve.log").open("w") as serve_log:
        server = subprocess.Popen(
            serve_cmd, stdout=serve_log, stderr=subprocess.STDOUT, start_new_session=True
        )
    browser: Browser | None = None
    try:
        wait_http(f"http://127.0.0.1:{args.web_port}/", 60.0, server)
        log.info("%s: %s %d-%d; %s in %s", args.rrd, args.timeline, first, last, url, browser_bin)
        try:
            browser = Browser(browser_bin, width, height, args.out / "chromium.log")
            viewer = Viewer(browser)
            # the viewer logs every shader it compiles with console.debug (megabytes of it
            # under SwiftShader); only warnings and errors matter here
            quiet = {"source": "console.debug = () => {};"}
            browser.call("Page.addScriptToEvaluateOnNewDocument", quiet, session=True)
            browser.call("Page.navigate", {"url": url}, session=True)
            st = wait_loaded(viewer, args.timeline, last, args.load_timeout_s)
            log.info("viewer %s has the whole recording after %.0f s (%d views)", st.version,
                     time.monotonic() - t0, len(st.views))  # fmt: skip
            steps = spread(first, last, args.shots)
            if args.steps:
                steps = sorted({min(max(int(v), first), last) for v in args.steps.split(",")})
            for t in steps:
                shots[t], found = show_step(viewer, args, t)
                failures += found
            if args.tabs:
                failures += show_tabs(viewer, args, last)
            for name in args.maximize:
                failures += show_alone(viewer, args, name, last)
            entries = viewer.logs()
            with (args.out / "viewer-log.txt").open("w") as f:
                f.writelines(f"{level}: {text}\n" for level, text in entries)
            failures += [f"viewer log: {line[:300]}" for line in viewer_warnings(entries)]
        except CheckError as e:
            failures.append(str(e))
        if browser is not None:
            with contextlib.suppress(CheckError):
                browser.pump(1)
            failures += [f"console: {line[:300]}" for line in bad_lines(browser.console.lines)]
            with (args.out / "console.txt").open("w") as f:
                f.writelines(f"{level}: {text}\n" for level, text in browser.console.lines)
    finally:
        if browser is not None:
            browser.close()
        stop(server)
    failures += screenshot_failures(shots, args)
    log.info("took %.0f s", time.monotonic() - t0)
    return failures


def show_step(
    viewer: Viewer, args: argparse.Namespace, t: int
) -> tuple[npt.NDArray[np.uint8], list[str]]:
    """Move the cursor to step ``t`` (paused), screenshot; the views' reports there."""
    viewer.set_time(args.timeline, t)
    viewer.settle(args.settle_s)
    st = viewer.state()
    failures = []
    if st.cursor != (args.timeline, t):
        failures.append(f"asked for {args.timeline} {t}, the viewer is at {st.cursor}")
    img = viewer.browser.screenshot(args.out / f"step_{t}.png")
    failures += [f"step {t}: view {v.name!r}: {r}" for v in st.views for r in v.reports]
    log.info("step %d: screenshot step_%d.png", t, t)
    return img, failures


def _as_list(value: Any) -> list[str]:
    """A blueprint JSON field that may hold one value or an array of them."""
    if value is None:
        return []
    return [str(v) for v in value] if isinstance(value, list) else [str(value)]


def show_tabs(viewer: Viewer, args: argparse.Namespace, last: int) -> list[str]:
    """Bring each tab container's 2nd, 3rd, … tab to the front, screenshot, then restore.

    A view's reports are those of the last time it was drawn, so this is what gets the views
    kept behind tabs (height map, rooms, Φ, snapshots, events, …) checked too.
    """
    bp = json.loads(_str(viewer.control(GET_BLUEPRINT, b""), 2))
    tabs: dict[str, tuple[list[str], list[str]]] = {}  # path -> (active tab, tabs)
    for path, arch in bp.items():
        c = arch.get("ContainerBlueprint", {})
        if c.get("container_kind") == "Tabs" and len(_as_list(c.get("contents"))) > 1:
            tabs[path] = (_as_list(c.get("active_tab")), _as_list(c.get("contents")))
    names = {f"/view/{v.view_id}": v.name for v in viewer.state().views}
    failures: list[str] = []
    for k in range(1, max((len(c) for _, c in tabs.values()), default=0)):
        front = {path: c[k] for path, (_, c) in tabs.items() if k < len(c)}
        viewer.set_blueprint(
            {p: {"ContainerBlueprint": {"active_tab": v}} for p, v in front.items()}
        )
        viewer.settle(args.settle_s)
        img = viewer.browser.screenshot(args.out / f"tabs_{k}.png")
        shown = {names.get(v, v) for v in front.values()}
        failures += [
            f"step {last}, tab {v.name!r}: {r}"
            for v in viewer.state().views
            if v.name in shown
            for r in v.reports
        ]
        if flat_fraction(img) > args.max_flat:
            failures.append(f"tabs_{k}.png: blank screenshot")
        log.info("tabs in front: %s: screenshot tabs_%d.png", ", ".join(sorted(shown)), k)
    restore = {p: {"ContainerBlueprint": {"active_tab": a[0]}} for p, (a, _) in tabs.items() if a}
    if restore:
        viewer.set_blueprint(restore)
        viewer.settle(0.5)
    return failures


def show_alone(viewer: Viewer, args: argparse.Namespace, name: str, last: int) -> list[str]:
    """Show the view called ``name`` alone (maximised) and screenshot it."""
    views = [v for v in viewer.state().views if v.name == name]
    if not views:
        return [f"--maximize {name}: no such view"]
    viewer.maximize(views[0].view_id)
    viewer.settle(args.settle_s)
    file = "view_" + (re.sub(r"[^A-Za-z0-9]+", "_", name).strip("_") or "x") + ".png"
    viewer.browser.screenshot(args.out / file)
    reports = [r for v in viewer.state().views if v.view_id == views[0].view_id for r in v.reports]
    viewer.maximize(None)
    viewer.settle(0.5)
    log.info("view %s alone: screenshot %s", name, file)
    return [f"step {last}, view {name!r} alone: {r}" for r in reports]


def screenshot_failures(
    shots: dict[int, npt.NDArray[np.uint8]], args: argparse.Namespace
) -> list[str]:
    """Blank screenshots, identical ones at different steps, a difference to ``--reference``."""
    failures = []
    for t, img in shots.items():
        flat = flat_fraction(img)
        if flat > args.max_flat:
            failures.append(f"step {t}: blank screenshot ({100 * flat:.0f} % one colour)")
    steps = sorted(shots)
    for a, b in pairwise(steps):
        if np.array_equal(shots[a], shots[b]):
            failures.append(f"steps {a} and {b} look the same: the time cursor moved nothing")
    if args.reference is not None and steps:
        ref = cv2.imread(str(args.reference), cv2.IMREAD_COLOR)
        if ref is None:
            failures.append(f"{args.reference}: not an image")
        else:
            d = mean_diff(shots[steps[-1]], np.asarray(ref, np.uint8))
            log.info("mean difference to %s: %.1f", args.reference, d)
            if d > args.max_diff:
                failures.append(f"differs from {args.reference}: {d:.1f} > {args.max_diff}")
    return failures


def main(argv: list[str] | None = None) -> int:
    """Serve, scrub, screenshot, check; 0 when every check passes, 1 otherwise."""
    ap = argparse.ArgumentParser(description=(__doc__ or "").split("\n", 1)[0])
    ap.add_argument("rrd", type=Path, help="the recording (.rrd)")
    ap.add_argument("--out", type=Path, default=Path("out/web"), help="folder for screenshots")
    ap.add_argument("--browser", default=None, help="Chromium binary (default: found on PATH)")
    ap.add_argument("--rerun", default=None, help="rerun binary (default: next to python)")
    ap.add_argument("--web-port", type=int, default=9190, help="web viewer HTTP port")
    ap.add_argument("--grpc-port", type=int, default=9877, help="rerun gRPC relay port")
    ap.add_argument("--timeline", default="step", help="the timeline to scrub")
    ap.add_argument("--shots", type=int, default=5, help="steps to visit, first to last (≥ 2)")
    ap.add_argument("--steps", default=None, help="the steps to visit instead, e.g. 0,20,208")
    ap.add_argument("--tabs", action=argparse.BooleanOptionalAction, default=True,
                    help="at the last step, bring every tab to the front in turn")  # fmt: skip
    ap.add_argument("--maximize", action="append", default=[], metavar="VIEW",
                    help="at the last step, show this view (by name) alone")  # fmt: skip
    ap.add_argument("--settle-s", type=float, default=1.0, help="wait after each change")
    ap.add_argument("--load-timeout-s", type=float, default=240.0, help="wait for the data")
    ap.add_argument("--size", default="1600,1000", help="window size W,H")
    ap.add_argument("--reference", type=Path, default=None, help="expected last screenshot")
    ap.add_argument("--max-diff", type=float, default=25.0, help="allowed mean difference")
    ap.add_argument("--max-flat", type=float, default=0.9, help="allowed share of one colour")
    args = ap.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    if not args.rrd.is_file():
        raise SystemExit(f"{args.rrd}: no such recording")
    failures = check(args)
    for f in failures:
        log.error("FAIL %s", f)
    if not failures:
        log.info("OK: no viewer errors in the console, the viewer's log or its views' reports; "
                 "screenshots in %s", args.out)  # fmt: skip
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
