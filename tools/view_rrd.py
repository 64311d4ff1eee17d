"""Open a recording in the real Rerun web viewer, in headless Chromium, and look at it.

    .venv/bin/python tools/view_rrd.py out/fig09.rrd --png out/fig09_viewer.png [--at 1.4] [--json r.json]

Serves the .rrd with the rerun binary that ships with the installed rerun-sdk
(``site-packages/rerun_cli/rerun --serve-web --bind 127.0.0.1``), opens the bundled web viewer in Debian's Chromium
(software WebGL: ``--use-angle=swiftshader --enable-unsafe-swiftshader``) through
Python Playwright, waits until the recording has arrived and the picture has stopped
changing, collects the browser console, reads the viewer's own state (its Viewer Control
API, ``window._handle.viewer_state()``: views, their warnings, the time cursor, the play
state), pauses it (at ``--at T`` seconds, else where playback is) and saves a screenshot
once the picture holds still.

Nothing leaves 127.0.0.1: every other request (web fonts, the welcome screen's examples)
is aborted, and the console lines that only say so, or that the GPU is a software one,
are set apart as ``environment`` rather than counted as problems.

Needs ``apt-get install chromium`` (or CHROMIUM=/path) and ``pip install -e ".[browser]"``.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.parse
import urllib.request
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

CHROMIUM = os.environ.get("CHROMIUM", "/usr/bin/chromium")
CHROMIUM_FLAGS = ("--use-angle=swiftshader", "--enable-unsafe-swiftshader")
STABLE_TRIES = 10
PLAY_STATES = {0: "unspecified", 1: "paused", 2: "playing", 3: "following"}
ENVIRONMENT = (  # console lines about this machine (offline, no GPU), not about the recording
    "Failed to load resource",
    "Failed to fetch",
    "Failed to load examples",
    "Software rasterizer detected",
    "Unhandled egui viewport command",
    "using deprecated parameters for the initialization function",
    "No available adapters",
    # a slow machine: the blueprint (its time panel names sim_time) can arrive before the first
    # data chunk, and the viewer says so once; the timeline is there once the data is
    'Timeline "sim_time" not found',
)


def rerun_cli() -> Path:
    """The real rerun binary of the installed rerun-sdk (``rerun_cli/rerun``), not the
    console script ``.venv/bin/rerun``: that one runs the binary as a child process, and
    ending the script leaves the server running."""
    try:
        import rerun_cli as package
    except ImportError:
        return Path(sys.executable).parent / "rerun"
    return Path(package.__file__).parent / "rerun"


def browser_missing() -> str | None:
    """Why the harness cannot run here, or None."""
    if not Path(CHROMIUM).exists():
        return f"no Chromium at {CHROMIUM} (apt-get install chromium, or set CHROMIUM)"
    if not rerun_cli().exists():
        return f"no rerun CLI at {rerun_cli()}"
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return 'Python Playwright is not installed (pip install -e ".[browser]")'
    return None


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@contextmanager
def serve(rrd: Path, timeout_s: float = 30.0) -> Iterator[str]:
    """Serve rrd with the real rerun CLI on 127.0.0.1; yields the viewer's URL."""
    web, grpc = _free_port(), _free_port()
    cmd = [str(rerun_cli()), "--serve-web", "--bind", "127.0.0.1", "--web-viewer-port", str(web)]
    cmd += ["--port", str(grpc), str(rrd)]
    env = {**os.environ, "RERUN_ANALYTICS": "0"}
    log = tempfile.TemporaryFile()  # not a pipe: the server logs a lot and would block on a full one
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=log, env=env, start_new_session=True)
    try:
        deadline = time.monotonic() + timeout_s
        while True:
            try:
                urllib.request.urlopen(f"http://127.0.0.1:{web}/", timeout=1).close()
                break
            except OSError:
                if proc.poll() is not None or time.monotonic() > deadline:
                    log.seek(0)
                    raise RuntimeError(f"rerun --serve-web did not start: {log.read().decode()[-2000:]}") from None
                time.sleep(0.2)
        source = urllib.parse.quote(f"rerun+http://127.0.0.1:{grpc}/proxy", safe="")
        yield f"http://127.0.0.1:{web}/?url={source}&persist=0&notebook=0&renderer=webgl"
    finally:
        os.killpg(proc.pid, signal.SIGTERM)  # its own session: the server and anything it started
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
        log.close()


# -- the viewer's state: protobuf (rerun.viewer_control.v1alpha1), decoded by hand -------------


def _varint(b: bytes, i: int) -> tuple[int, int]:
    value = shift = 0
    while True:
        c = b[i]
        i += 1
        value |= (c & 0x7F) << shift
        shift += 7
        if c < 0x80:
            return value, i


def _fields(b: bytes) -> list[tuple[int, int | bytes]]:
    """(field number, varint or raw bytes) of one protobuf message."""
    out: list[tuple[int, int | bytes]] = []
    i = 0
    while i < len(b):
        key, i = _varint(b, i)
        number, wire = key >> 3, key & 7
        if wire == 0:
            value, i = _varint(b, i)
            out.append((number, value))
        elif wire == 2:
            n, i = _varint(b, i)
            out.append((number, b[i : i + n]))
            i += n
        elif wire in (1, 5):
            width = 8 if wire == 1 else 4
            out.append((number, int.from_bytes(b[i : i + width], "little")))
            i += width
        else:
            raise ValueError(f"wire type {wire}")
    return out


def _one(msg: bytes, number: int, default: Any = None) -> Any:
    return next((v for f, v in _fields(msg) if f == number), default)


def _all(msg: bytes, number: int) -> list[Any]:
    return [v for f, v in _fields(msg) if f == number]


def _text(value: Any) -> str:
    return value.decode() if isinstance(value, bytes) else ""


def _signed(value: int) -> int:
    return value - (1 << 64) if value >= 1 << 63 else value


def _time(msg: bytes | None, number: int = 1) -> int | None:
    """The int64 ``time`` of a TimelineTime (0 is omitted on the wire); None if unset."""
    return None if msg is None else _signed(_one(msg, number, 0))


def decode_state(b: bytes) -> dict[str, Any]:
    """GetStateResponse -> dict (field numbers from the descriptor in rerun_bindings 0.46)."""
    recordings = []
    for rec in _all(b, 3):
        timelines = []
        for tl in _all(rec, 2):
            span = _one(tl, 3)
            timelines.append({"name": _text(_one(_one(tl, 1, b""), 1)), "start": _time(span, 1), "end": _time(span, 2)})
        cursor = _one(rec, 3)
        recordings.append(
            {
                "store_id": _text(_one(rec, 1)),
                "timelines": timelines,
                "cursor_timeline": _text(_one(_one(cursor, 1, b""), 1)) if cursor else None,
                "cursor": _time(_one(cursor, 3)) if cursor else None,
                "play_state": PLAY_STATES.get(_one(rec, 5, 0), "?"),
            }
        )
    views = [
        {
            "name": _text(_one(v, 3)),
            "class": _text(_one(v, 2)),
            "origin": _text(_one(v, 4)),
            "visible": bool(_one(v, 5, 0)),
            "reports": [f"{_text(_one(r, 1))}: {_text(_one(r, 2))}" for r in _all(v, 6)],
        }
        for v in _all(b, 5)
    ]
    return {
        "active": _text(_one(b, 2)),
        "recordings": recordings,
        "views": views,
        "viewer_version": _text(_one(b, 6)),
    }


def _field(number: int, payload: bytes | int) -> bytes:
    def varint(n: int) -> bytes:
        out = bytearray()
        n &= (1 << 64) - 1
        while True:
            out.append((n & 0x7F) | (0x80 if n > 0x7F else 0))
            n >>= 7
            if not n:
                return bytes(out)

    if isinstance(payload, int):
        return varint(number << 3) + varint(payload)
    return varint(number << 3 | 2) + varint(len(payload)) + payload


def set_time_request(store_id: str, timeline: str, time_ns: int, paused: bool = True) -> bytes:
    """ViewerControlRequest{set_time_cursor: {store_id, timeline, time, play_state}}."""
    body = _field(1, store_id.encode()) + _field(2, _field(1, timeline.encode()))
    body += _field(3, _field(1, time_ns)) + _field(5, 1 if paused else 2)
    return _field(6, body)


# -- the browser --------------------------------------------------------------------------------


@dataclass
class ViewerReport:
    """What the viewer showed."""

    viewer_version: str = ""
    play_state: str = ""  # on open, before the harness paused it for the picture
    cursor_s: float | None = None  # on open
    shown_at_s: float | None = None  # in the picture
    timeline: dict[str, Any] = field(default_factory=dict)
    views: list[dict[str, Any]] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)  # console warnings/errors about the recording
    environment: list[str] = field(default_factory=list)  # console lines about this machine
    blocked_requests: list[str] = field(default_factory=list)
    screenshot: str = ""
    seconds_to_load: float = 0.0


def _state(page: Any) -> dict[str, Any] | None:
    raw = page.evaluate("() => window._handle ? Array.from(window._handle.viewer_state()) : null")
    return None if raw is None else decode_state(bytes(raw))


def _active(state: dict[str, Any] | None) -> dict[str, Any] | None:
    if not state:
        return None
    return next((r for r in state["recordings"] if r["store_id"] == state["active"]), None)


def look(
    rrd: str | Path,
    png: str | Path,
    *,
    at_s: float | None = None,
    size: tuple[int, int] = (1600, 900),
    theme: str = "light",
    timeout_s: float = 120.0,
) -> ViewerReport:
    """Serve rrd, open it in headless Chromium, wait for it, screenshot it to png."""
    from playwright.sync_api import sync_playwright

    report = ViewerReport(screenshot=str(png))
    console: list[tuple[str, str]] = []
    with serve(Path(rrd)) as url, sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=list(CHROMIUM_FLAGS))
        try:
            page = browser.new_page(viewport={"width": size[0], "height": size[1]})
            page.on("console", lambda m: console.append((m.type, m.text)))
            page.on("pageerror", lambda e: console.append(("error", str(e))))

            def route(r: Any) -> None:
                host = urllib.parse.urlparse(r.request.url).hostname
                if host in ("127.0.0.1", "localhost"):
                    r.continue_()
                else:
                    report.blocked_requests.append(r.request.url)
                    r.abort()

            page.route("**/*", route)
            start = time.monotonic()
            page.goto(f"{url}&theme={theme}")
            deadline = start + timeout_s
            end, steady = None, 0
            while steady < 3:  # the timeline's end stops moving: everything has arrived
                if time.monotonic() > deadline:
                    raise TimeoutError(f"the viewer did not load {rrd} in {timeout_s} s")
                time.sleep(1.0)
                rec = _active(_state(page))
                spans = [t["end"] for t in rec["timelines"]] if rec else []
                now = max((s for s in spans if s is not None), default=None)
                steady = steady + 1 if now is not None and now == end else 0
                end = now
            report.seconds_to_load = round(time.monotonic() - start, 1)
            state = _state(page)
            rec = _active(state)
            assert state is not None and rec is not None
            report.play_state, report.viewer_version = rec["play_state"], state["viewer_version"]
            report.cursor_s = None if rec["cursor"] is None else rec["cursor"] * 1e-9
            # pause (at at_s, or where playback is): a playing viewer never holds still for a picture
            paused_at = round(at_s * 1e9) if at_s is not None else (rec["cursor"] or 0)
            request = set_time_request(rec["store_id"], rec["cursor_timeline"] or "sim_time", paused_at)
            page.evaluate("async (b) => { await window._handle.viewer_control(new Uint8Array(b)); }", list(request))
            last = b""
            for _ in range(STABLE_TRIES):  # the picture stops changing (plots settle)
                time.sleep(1.0)
                shot = page.screenshot()
                if shot == last:
                    break
                last = shot
            Path(png).parent.mkdir(parents=True, exist_ok=True)
            Path(png).write_bytes(last)
            state = _state(page)
            assert state is not None
            rec = _active(state) or rec
            report.views = state["views"]
            report.shown_at_s = None if rec["cursor"] is None else rec["cursor"] * 1e-9
            report.timeline = next(
                (
                    {"name": t["name"], "start_s": (t["start"] or 0) * 1e-9, "end_s": (t["end"] or 0) * 1e-9}
                    for t in rec["timelines"]
                ),
                {},
            )
        finally:
            browser.close()
    for kind, text in console:
        if kind not in ("warning", "error"):
            continue
        line = " ".join(text.split())[:300]
        (report.environment if any(n in text for n in ENVIRONMENT) else report.problems).append(line)
    return report


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("rrd", type=Path)
    parser.add_argument("--png", type=Path, required=True, help="screenshot to write")
    parser.add_argument("--at", type=float, default=None, help="pause at this time (s) before the screenshot")
    parser.add_argument("--size", default="1600x900", help="viewport WIDTHxHEIGHT in CSS pixels")
    parser.add_argument("--theme", choices=("light", "dark"), default="light")
    parser.add_argument("--json", type=Path, default=None, help="write the report here as JSON")
    args = parser.parse_args(argv)
    missing = browser_missing()
    if missing:
        print(f"view_rrd: {missing}", file=sys.stderr)
        return 2
    width, height = (int(v) for v in args.size.lower().split("x"))
    report = look(args.rrd, args.png, at_s=args.at, size=(width, height), theme=args.theme)
    text = json.dumps(asdict(report), indent=2)
    if args.json:
        args.json.write_text(text + "\n", encoding="utf-8")
    print(text)
    return 1 if report.problems or any(v["reports"] for v in report.views) else 0


if __name__ == "__main__":
    sys.exit(main())
