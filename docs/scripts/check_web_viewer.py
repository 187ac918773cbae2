"""Open a recording in rerun's web viewer in headless Chromium: screenshot it, check the console.

Run from the repository root, on a machine with Chromium (or Chrome) installed::

    sapnav run --tree sapnav --house 1 --granularity region --record out/run.rrd
    .venv/bin/python docs/scripts/check_web_viewer.py out/run.rrd --out out/web.png

It serves the file with ``rerun FILE --serve-web`` (the web viewer over HTTP plus a gRPC
relay, both on 127.0.0.1), loads the viewer's URL in headless Chromium with a software GPU
(SwiftShader), waits ``--wait-s`` seconds of virtual time, saves a screenshot and reads
Chromium's console log. It fails (exit 1) when

* the console shows one of the viewer errors a recording must not cause (``ERROR_PATTERNS``:
  "video stream codec details … changed", "not supported", a Rust panic), or
* the screenshot is blank: one colour covers more than ``--max-flat`` of it (the viewer did
  not draw), or
* ``--reference PNG`` is given and the screenshot differs from it by more than
  ``--max-diff`` (mean absolute difference per channel, 0-255, after resizing to its size).

This is how the recording checks in docs/watching.md are meant to be repeated in a real
browser. **It was not run where it was written**: that machine had no Chromium and no way to
download one, so the script is tested only as far as ``rerun --serve-web`` serving the viewer.
"""

from __future__ import annotations

import argparse
import logging
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path
from urllib.parse import quote

import cv2
import numpy as np
import numpy.typing as npt

log = logging.getLogger("check_web_viewer")

#: Console messages that mean the viewer could not show part of the recording.
ERROR_PATTERNS = (
    r"video stream codec details .* changed",
    r"[Nn]ot supported",
    r"panicked at",
)
BROWSERS = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable", "chrome")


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


def console_errors(log_text: str) -> list[str]:
    """Chromium log lines that match one of ``ERROR_PATTERNS``."""
    pats = [re.compile(p) for p in ERROR_PATTERNS]
    return [line for line in log_text.splitlines() if any(p.search(line) for p in pats)]


def flat_fraction(img: npt.NDArray[np.uint8]) -> float:
    """The share of pixels that have the image's most common colour."""
    flat = img.reshape(-1, img.shape[-1])
    _, counts = np.unique(flat, axis=0, return_counts=True)
    return float(counts.max()) / float(flat.shape[0])


def mean_diff(img: npt.NDArray[np.uint8], ref: npt.NDArray[np.uint8]) -> float:
    """Mean absolute per-channel difference after resizing ``img`` to ``ref``'s size."""
    resized = cv2.resize(img, (ref.shape[1], ref.shape[0]), interpolation=cv2.INTER_AREA)
    return float(np.abs(resized.astype(np.int16) - ref.astype(np.int16)).mean())


def main(argv: list[str] | None = None) -> int:
    """Serve, screenshot, check; 0 when every check passes, 1 otherwise."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    ap.add_argument("rrd", type=Path, help="the recording (.rrd)")
    ap.add_argument("--out", type=Path, default=Path("out/web-viewer.png"), help="screenshot")
    ap.add_argument("--browser", default=None, help="Chromium binary (default: found on PATH)")
    ap.add_argument("--rerun", default=None, help="rerun binary (default: next to python)")
    ap.add_argument("--web-port", type=int, default=9190, help="web viewer HTTP port")
    ap.add_argument("--grpc-port", type=int, default=9877, help="rerun gRPC relay port")
    ap.add_argument("--wait-s", type=float, default=30.0, help="virtual time before the shot")
    ap.add_argument("--size", default="1600,1000", help="window size W,H")
    ap.add_argument("--reference", type=Path, default=None, help="expected screenshot (PNG)")
    ap.add_argument("--max-diff", type=float, default=25.0, help="allowed mean difference")
    ap.add_argument("--max-flat", type=float, default=0.9, help="allowed share of one colour")
    args = ap.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    if not args.rrd.is_file():
        raise SystemExit(f"{args.rrd}: no such recording")
    browser = find_browser(args.browser)
    rerun = args.rerun or shutil.which("rerun") or str(Path(sys.executable).with_name("rerun"))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    relay = quote(f"rerun+http://127.0.0.1:{args.grpc_port}/relay", safe="")
    url = f"http://127.0.0.1:{args.web_port}/?url={relay}"
    serve_cmd = [rerun, str(args.rrd), "--serve-web", "--web-viewer-port", str(args.web_port)]
    serve_cmd += ["--port", str(args.grpc_port)]
    # its own session: ``rerun`` is a Python wrapper around the viewer binary, and stopping
    # the session's process group stops both (and nothing else)
    server = subprocess.Popen(
        serve_cmd,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    failures: list[str] = []
    try:
        wait_http(f"http://127.0.0.1:{args.web_port}/", 60.0, server)
        log.info("viewer at %s; screenshot with %s", url, browser)
        shot = subprocess.run(
            [
                browser,
                "--headless=new",
                "--no-sandbox",
                "--use-angle=swiftshader",
                "--enable-unsafe-swiftshader",
                "--enable-logging=stderr",
                "--v=0",
                f"--window-size={args.size}",
                f"--virtual-time-budget={int(args.wait_s * 1000)}",
                f"--screenshot={args.out.resolve()}",
                url,
            ],
            capture_output=True,
            text=True,
            timeout=args.wait_s + 120,
            check=False,
        )
        errors = console_errors(shot.stdout + shot.stderr)
        failures += [f"console: {line.strip()[:300]}" for line in errors]
        img = cv2.imread(str(args.out), cv2.IMREAD_COLOR)
        if img is None:
            failures.append(f"no screenshot written (Chromium exit {shot.returncode})")
        else:
            flat = flat_fraction(np.asarray(img, dtype=np.uint8))
            log.info("screenshot %s: %dx%d, most common colour %.0f %%", args.out,
                     img.shape[1], img.shape[0], 100 * flat)  # fmt: skip
            if flat > args.max_flat:
                failures.append(f"blank screenshot: {100 * flat:.0f} % one colour")
            if args.reference is not None:
                ref = cv2.imread(str(args.reference), cv2.IMREAD_COLOR)
                if ref is None:
                    failures.append(f"{args.reference}: not an image")
                else:
                    d = mean_diff(np.asarray(img, np.uint8), np.asarray(ref, np.uint8))
                    log.info("mean difference to %s: %.1f", args.reference, d)
                    if d > args.max_diff:
                        failures.append(f"differs from {args.reference}: {d:.1f} > {args.max_diff}")
    finally:
        stop(server)
    for f in failures:
        log.error("FAIL %s", f)
    if not failures:
        log.info("OK: no viewer errors in the console, the screenshot is not blank")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
