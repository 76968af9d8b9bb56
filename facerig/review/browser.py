"""Opening a written page in headless Chromium and reporting what loaded.

Drives the browser over the DevTools protocol on a pipe (``--remote-debugging-pipe``: JSON
messages ending in NUL on file descriptors 3 and 4), so nothing but the browser is needed:
the page is opened from ``file://``, every image and video is asked whether it decoded, the
console, uncaught exceptions and failed loads are collected, and a screenshot is taken.
"""

from __future__ import annotations

import base64
import json
import os
import shutil
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from facerig.errors import FacerigError, MissingBackend

__all__ = ["CHROMIUM", "PageReport", "find_chromium", "check_page"]

CHROMIUM = ("/usr/bin/chromium", "chromium", "chromium-browser", "google-chrome")
_FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
          "--disable-background-networking", "--disable-component-update", "--disable-sync",
          "--mute-audio", "--remote-debugging-pipe")

# Waits for every video to have its first frame (or to fail), then lists what loaded.
_MEDIA = """
(async () => {
  const videos = [...document.querySelectorAll('video')];
  await Promise.all(videos.map(v => v.readyState >= 2 || v.error ? null : new Promise(done => {
    v.addEventListener('loadeddata', done, {once: true});
    v.addEventListener('error', done, {once: true});
    v.querySelectorAll('source').forEach(s => s.addEventListener('error', done, {once: true}));
    setTimeout(done, %d);
  })));
  return {
    images: [...document.images].map(i => [i.currentSrc || i.src, i.complete && i.naturalWidth > 0]),
    videos: videos.map(v => [v.currentSrc, v.readyState >= 2 && v.videoWidth > 0]),
    height: document.documentElement.scrollHeight,
  };
})()
"""


@dataclass(frozen=True)
class PageReport:
    """What a page loaded: each image and video with whether it decoded, every console
    error, exception and failed load, and a PNG screenshot of the whole page."""

    images: list[tuple[str, bool]]
    videos: list[tuple[str, bool]]
    errors: list[str]
    screenshot: bytes

    @property
    def ok(self) -> bool:
        return (not self.errors and all(ok for _, ok in self.images)
                and all(ok for _, ok in self.videos))


def find_chromium() -> str | None:
    """The first Chromium on this machine, or None."""
    for name in CHROMIUM:
        found = shutil.which(name) if not os.path.isabs(name) else (name if os.access(name, os.X_OK) else None)
        if found:
            return found
    return None


class _Pipe:
    """The DevTools protocol over the browser's pipe: commands out, replies and events in."""

    def __init__(self, browser: str, profile: str) -> None:
        to_browser_r, self._out = os.pipe()
        self._in, from_browser_w = os.pipe()

        def wire() -> None:  # the browser reads fd 3 and writes fd 4
            reading, writing = os.dup(to_browser_r), os.dup(from_browser_w)  # off 3 and 4
            os.dup2(reading, 3)
            os.dup2(writing, 4)

        self.process = subprocess.Popen(
            [browser, *_FLAGS, f"--user-data-dir={profile}", "about:blank"],
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
            preexec_fn=wire, pass_fds=(3, 4))  # kept open past wire()
        os.close(to_browser_r)
        os.close(from_browser_w)
        self._buffer = b""
        self._next = 0
        self.events: list[dict] = []

    def _read(self, deadline: float) -> dict:
        while b"\0" not in self._buffer:
            if time.monotonic() > deadline:
                raise FacerigError("Chromium did not answer in time")
            chunk = os.read(self._in, 1 << 20)
            if not chunk:
                raise FacerigError("Chromium closed its DevTools pipe")
            self._buffer += chunk
        message, self._buffer = self._buffer.split(b"\0", 1)
        return json.loads(message)

    def call(self, method: str, params: dict | None = None, *, session: str | None = None,
             timeout: float = 30.0) -> dict:
        self._next += 1
        message = {"id": self._next, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        os.write(self._out, json.dumps(message).encode() + b"\0")
        deadline = time.monotonic() + timeout
        while True:
            reply = self._read(deadline)
            if reply.get("id") == self._next:
                if "error" in reply:
                    raise FacerigError(f"Chromium: {method}: {reply['error'].get('message')}")
                return reply.get("result", {})
            self.events.append(reply)

    def wait_for(self, method: str, timeout: float) -> None:
        deadline = time.monotonic() + timeout
        while not any(event.get("method") == method for event in self.events):
            self.events.append(self._read(deadline))

    def close(self) -> None:
        try:
            self.call("Browser.close", timeout=5)
        except (FacerigError, OSError):
            pass
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        os.close(self._in)
        os.close(self._out)


def _errors(events: list[dict]) -> list[str]:
    urls = {event["params"]["requestId"]: event["params"]["request"]["url"]
            for event in events if event.get("method") == "Network.requestWillBeSent"}
    errors = []
    for event in events:
        method, params = event.get("method"), event.get("params", {})
        if method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
            errors.append("console: " + " ".join(str(a.get("value", a.get("description")))
                                                 for a in params.get("args", [])))
        elif method == "Runtime.exceptionThrown":
            details = params.get("exceptionDetails", {})
            errors.append("exception: " + details.get("exception", {}).get(
                "description", details.get("text", "")))
        elif method == "Log.entryAdded" and params.get("entry", {}).get("level") == "error":
            entry = params["entry"]
            errors.append(f"log: {entry.get('text')} {entry.get('url', '')}".strip())
        elif method == "Network.loadingFailed" and not params.get("canceled"):
            errors.append(f"load failed: {params.get('errorText')} "
                          f"{urls.get(params.get('requestId'), '')}".strip())
    return errors


def check_page(page: str | os.PathLike, *, width: int = 1280, height: int = 900,
               timeout: float = 30.0, browser: str | None = None) -> PageReport:
    """Open ``page`` (a file) from ``file://`` in headless Chromium and report what loaded."""
    browser = browser or find_chromium()
    if browser is None:
        raise MissingBackend("opening the review page", "chromium",
                             f"none of {', '.join(CHROMIUM)} found")
    url = Path(page).resolve().as_uri()
    with tempfile.TemporaryDirectory(prefix="facerig-chromium-") as profile:
        pipe = _Pipe(browser, profile)
        try:
            target = pipe.call("Target.createTarget", {"url": "about:blank"})["targetId"]
            session = pipe.call("Target.attachToTarget",
                                {"targetId": target, "flatten": True})["sessionId"]
            for domain in ("Page", "Runtime", "Log", "Network"):
                pipe.call(f"{domain}.enable", session=session)
            pipe.call("Emulation.setDeviceMetricsOverride", {
                "width": width, "height": height, "deviceScaleFactor": 1, "mobile": False},
                session=session)
            pipe.call("Page.navigate", {"url": url}, session=session)
            pipe.wait_for("Page.loadEventFired", timeout)
            media = pipe.call("Runtime.evaluate", {
                "expression": _MEDIA % int(timeout * 1000 / 2), "awaitPromise": True,
                "returnByValue": True}, session=session, timeout=timeout)["result"]["value"]
            shot = pipe.call("Page.captureScreenshot", {
                "format": "png", "captureBeyondViewport": True}, session=session)
        finally:
            pipe.close()
    return PageReport(
        images=[tuple(item) for item in media["images"]],
        videos=[tuple(item) for item in media["videos"]],
        errors=_errors(pipe.events),
        screenshot=base64.b64decode(shot["data"]),
    )
