"""Debian's Chromium, headless, driven through the DevTools protocol over a
pipe (--remote-debugging-pipe: JSON messages separated by NUL bytes on file
descriptors 3 and 4), so no port is opened and no package beyond the
standard library is needed.

    with HeadlessChromium() as browser:
        page = browser.open("file:///.../model.html")
        page.evaluate("document.title")
        page.screenshot(Path("shot.png"))
        page.requests  # every URL the page asked for

The browser runs with a new empty profile and with everything that could
reach the network switched off; a page that still asks for an http(s) URL
shows it in `requests`.
"""

import base64
import fcntl
import json
import os
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--hide-scrollbars",
    "--remote-debugging-pipe",
]


def find_chromium():
    """Path of Debian's chromium, or None."""
    return shutil.which("chromium")


class ProtocolError(RuntimeError):
    pass


class Page:
    def __init__(self, browser, session):
        self._browser = browser
        self._session = session
        self.requests = []

    def call(self, method, params=None):
        return self._browser.call(method, params, self._session)

    def evaluate(self, expression):
        """The JSON-serialisable value of a JavaScript expression."""
        result = self.call(
            "Runtime.evaluate", {"expression": expression, "returnByValue": True, "awaitPromise": True}
        )
        if "exceptionDetails" in result:
            raise ProtocolError(f"{expression!r} threw: {result['exceptionDetails']}")
        return result["result"].get("value")

    def screenshot(self, path: Path, width=1200):
        """A PNG of the whole page, `width` CSS pixels wide."""
        height = self.evaluate("Math.ceil(document.documentElement.scrollHeight)")
        self.call(
            "Emulation.setDeviceMetricsOverride",
            {"width": width, "height": min(int(height), 16000), "deviceScaleFactor": 1, "mobile": False},
        )
        shot = self.call("Page.captureScreenshot", {"format": "png", "captureBeyondViewport": True})
        path.write_bytes(base64.b64decode(shot["data"]))
        return path


class HeadlessChromium:
    def __init__(self, executable=None, timeout=60.0):
        self.executable = executable or find_chromium()
        if self.executable is None:
            raise FileNotFoundError("chromium is not installed (bash tests/install_chromium.sh)")
        self.timeout = timeout
        self._next_id = 0
        self._buffer = b""
        self._events = []

    def __enter__(self):
        self._profile = tempfile.mkdtemp(prefix="mrbd-chromium-")
        to_browser_r, self._to_browser = os.pipe()
        self._from_browser, from_browser_w = os.pipe()

        def wire_fds():  # in the child: its fd 3 reads our commands, fd 4 writes its answers
            # Copy both ends above 9 first, so neither dup2 can overwrite the other end.
            high = [fcntl.fcntl(fd, fcntl.F_DUPFD, 10) for fd in (to_browser_r, from_browser_w)]
            os.dup2(high[0], 3)
            os.dup2(high[1], 4)

        self._log = open(Path(self._profile) / "chromium.log", "wb")  # noqa: SIM115 (closed in __exit__)
        self._process = subprocess.Popen(
            [self.executable, *FLAGS, f"--user-data-dir={self._profile}", "about:blank"],
            # 3 and 4 survive the closing of inherited descriptors, which runs after wire_fds.
            pass_fds=(3, 4),
            preexec_fn=wire_fds,
            stdin=subprocess.DEVNULL,
            stdout=self._log,
            stderr=self._log,
        )
        os.close(to_browser_r)
        os.close(from_browser_w)
        return self

    def __exit__(self, *exc):
        try:
            self.call("Browser.close")
            self._process.wait(timeout=10)
        except Exception:  # noqa: BLE001 (the browser may be gone already)
            self._process.kill()
            self._process.wait()
        finally:
            os.close(self._to_browser)
            os.close(self._from_browser)
            self._log.close()
            shutil.rmtree(self._profile, ignore_errors=True)

    def log(self):
        """Chromium's own stderr/stdout so far (for failure messages)."""
        return (Path(self._profile) / "chromium.log").read_text(errors="replace")[-4000:]

    def _send(self, method, params, session):
        self._next_id += 1
        message = {"id": self._next_id, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        os.write(self._to_browser, json.dumps(message).encode() + b"\0")
        return self._next_id

    def _receive(self, deadline):
        while b"\0" not in self._buffer:
            if time.monotonic() > deadline:
                raise TimeoutError(f"chromium did not answer within {self.timeout} s:\n{self.log()}")
            chunk = os.read(self._from_browser, 1 << 16)
            if not chunk:
                raise ProtocolError(f"chromium closed the pipe:\n{self.log()}")
            self._buffer += chunk
        message, self._buffer = self._buffer.split(b"\0", 1)
        return json.loads(message)

    def call(self, method, params=None, session=None):
        wanted = self._send(method, params, session)
        deadline = time.monotonic() + self.timeout
        while True:
            message = self._receive(deadline)
            if message.get("id") == wanted:
                if "error" in message:
                    raise ProtocolError(f"{method}: {message['error']}")
                return message["result"]
            self._events.append(message)

    def wait_for(self, method, session, deadline):
        for i, event in enumerate(self._events):
            if event.get("method") == method and event.get("sessionId") == session:
                return self._events.pop(i)
        while True:
            message = self._receive(deadline)
            if message.get("method") == method and message.get("sessionId") == session:
                return message
            self._events.append(message)

    def open(self, url):
        """A new tab with `url` loaded (its load event fired), recording every request."""
        target = self.call("Target.createTarget", {"url": "about:blank"})["targetId"]
        session = self.call("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        page = Page(self, session)
        page.call("Page.enable")
        page.call("Network.enable")
        page.call("Page.navigate", {"url": url})
        self.wait_for("Page.loadEventFired", session, time.monotonic() + self.timeout)
        for event in self._events:
            if event.get("method") == "Network.requestWillBeSent" and event.get("sessionId") == session:
                page.requests.append(event["params"]["request"]["url"])
        self._events = [e for e in self._events if e.get("sessionId") != session]
        return page
