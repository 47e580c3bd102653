"""The explorer page (explorer/web/) driven as a user drives it, in headless Chromium
(mrbd_validation.headless_chromium): opened offline with every request off the machine
blocked, its controls set and changed, its figures and traces read back at full precision.
Used by tests/test_explorer_page.py and the page-time benchmark (bench.explorer_page_cost)."""

import base64
import json
import time

import numpy as np

VIEWPORT = {"width": 1280, "height": 800, "deviceScaleFactor": 1, "mobile": False}
# Every scheme that could leave the machine; the page may use only file:, data: and blob:.
BLOCKED = ["http://*", "https://*", "ws://*", "wss://*", "ftp://*"]

# Sets the controls as a user would (value, then a change event), waits for the run it triggers
# and returns what the page shows.
APPLY = """(async (settings) => {
    const before = Number(document.body.dataset.runs);
    for (const [id, value] of Object.entries(settings)) {
        const el = document.getElementById(id);
        el.value = value;
        el.dispatchEvent(new Event('change', {bubbles: true}));
    }
    const deadline = performance.now() + 30000;
    while (Number(document.body.dataset.runs) === before || document.body.dataset.state === 'running') {
        if (performance.now() > deadline) throw new Error('the page did not simulate again');
        await new Promise(resolve => setTimeout(resolve, 10));
    }
    return SHOWN();
})"""

# Defines SHOWN(): the state, the error and the figures (full precision) the page shows.
SHOWN = """window.SHOWN = () => ({
    runs: Number(document.body.dataset.runs),
    state: document.body.dataset.state,
    error: document.getElementById('error').hidden ? '' : document.getElementById('error').textContent,
    figures: Object.fromEntries([...document.querySelectorAll('#figures output')].map(
        o => [o.id, o.dataset.value === '' ? null : Number(o.dataset.value)])),
    parameters: explorer.last ? explorer.last.parameters : null,
})"""


class Explorer:
    """One tab with the explorer page, opened offline; `requests` is every URL it asked for."""

    def __init__(self, browser, url):
        self.browser = browser
        self.page = browser.open("about:blank")
        self.page.call("Network.setBlockedURLs", {"urls": BLOCKED})
        self.page.call("Emulation.setDeviceMetricsOverride", VIEWPORT)
        self.page.call("Page.navigate", {"url": url})
        self.browser.wait_for("Page.loadEventFired", self.page._session, time.monotonic() + 60)
        self.page.evaluate(SHOWN)
        self.wait_until_settled()

    @property
    def requests(self):
        # The driver keeps the protocol's events it did not wait for; these are this tab's requests.
        return [
            e["params"]["request"]["url"]
            for e in self.browser._events
            if e.get("method") == "Network.requestWillBeSent" and e.get("sessionId") == self.page._session
        ]

    def wait_until_settled(self, timeout=60.0):
        deadline = time.monotonic() + timeout
        while self.page.evaluate("document.body.dataset.state") in ("loading", "running"):
            if time.monotonic() > deadline:
                raise TimeoutError("the page did not finish loading and simulating")
            time.sleep(0.05)
        return self.page.evaluate("SHOWN()")

    def apply(self, controls):
        return self.page.evaluate(f"({APPLY})({json.dumps(controls)})")

    def trace(self, name):
        """The last run's samples of one output (or of time), as the page holds them."""
        what = "time" if name == "time" else f"values[{json.dumps(name)}]"
        return np.array(self.page.evaluate(f"Array.from(explorer.last.result.{what})"))

    def screenshot(self, path):
        shot = self.page.call("Page.captureScreenshot", {"format": "png"})
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(base64.b64decode(shot["data"]))
        return path
