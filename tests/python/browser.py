"""Headless Chromium driven through the DevTools protocol, for the 3D view's tests: the
distribution's chromium with its background networking off and WebGL drawn by
SwiftShader (no GPU), one page whose console messages, exceptions and requests are
recorded. Only the websocket transport (websocket-client) is a dependency."""

import base64
import io
import json
import os
import shutil
import subprocess
import tempfile
import time
import urllib.request
from pathlib import Path

import websocket
from PIL import Image

FLAGS = [
    "--headless=new", "--no-first-run", "--no-default-browser-check", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--disable-default-apps", "--disable-extensions",
    "--disable-features=Translate,OptimizationHints,MediaRouter,AutofillServerCommunication",
    "--metrics-recording-only", "--no-pings", "--mute-audio", "--hide-scrollbars",
    # WebGL without a GPU: ANGLE on SwiftShader, asked for explicitly.
    "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist",
    "--remote-debugging-port=0", "--remote-allow-origins=*",
]


def executable():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


class Page:
    """One tab: commands by name, events kept in order."""

    def __init__(self, url_of_socket):
        self.socket = websocket.create_connection(url_of_socket, timeout=60, suppress_origin=True)
        self.next_id = 0
        self.events = []

    def call(self, method, **params):
        self.next_id += 1
        ask = self.next_id
        self.socket.send(json.dumps({"id": ask, "method": method, "params": params}))
        while True:
            message = json.loads(self.socket.recv())
            if message.get("id") == ask:
                if "error" in message:
                    raise RuntimeError(f"{method}: {message['error']}")
                return message.get("result", {})
            if "method" in message:
                self.events.append(message)

    def wait_for(self, method, since=0, timeout=60):
        """The first `method` event from event number `since` on, waiting for it."""
        deadline = time.monotonic() + timeout
        seen = since
        try:
            while True:
                for event in self.events[seen:]:
                    if event["method"] == method:
                        return event
                seen = len(self.events)
                if time.monotonic() > deadline:
                    raise TimeoutError(method)
                self.socket.settimeout(max(0.1, deadline - time.monotonic()))
                message = json.loads(self.socket.recv())
                if "method" in message:
                    self.events.append(message)
        finally:
            self.socket.settimeout(60)

    def evaluate(self, expression):
        result = self.call("Runtime.evaluate", expression=expression, returnByValue=True, awaitPromise=True)
        if "exceptionDetails" in result:
            raise RuntimeError(f"{expression}: {result['exceptionDetails']}")
        return result["result"].get("value")

    def screenshot(self):
        data = self.call("Page.captureScreenshot", format="png")["data"]
        return Image.open(io.BytesIO(base64.b64decode(data))).convert("RGB")

    def requests(self):
        return [e["params"]["request"]["url"] for e in self.events if e["method"] == "Network.requestWillBeSent"]

    def errors(self):
        """Console errors, uncaught exceptions and error log entries, as text."""
        found = []
        for e in self.events:
            p = e["params"]
            if e["method"] == "Runtime.consoleAPICalled" and p["type"] in ("error", "assert"):
                found.append("console: " + " ".join(str(a.get("value", a.get("description"))) for a in p["args"]))
            elif e["method"] == "Runtime.exceptionThrown":
                found.append("exception: " + json.dumps(p["exceptionDetails"])[:500])
            elif e["method"] == "Log.entryAdded" and p["entry"]["level"] == "error":
                found.append("log: " + p["entry"]["text"])
        return found


class Browser:
    """A chromium process with its own profile; `open(path)` loads a file in a new tab
    of width × height CSS pixels (device scale 1)."""

    def __init__(self):
        path = executable()
        if path is None:
            raise RuntimeError("no chromium: cargo xtask test installs it (apt-get install chromium)")
        self.profile = tempfile.mkdtemp(prefix="view-browser-")
        # Chromium's sandbox refuses to run as root (CI containers are).
        sandbox = ["--no-sandbox"] if os.geteuid() == 0 else []
        self.process = subprocess.Popen([path, *FLAGS, *sandbox, f"--user-data-dir={self.profile}", "about:blank"],
                                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        port_file = Path(self.profile) / "DevToolsActivePort"
        deadline = time.monotonic() + 60
        while not (port_file.exists() and port_file.read_text().count("\n") >= 1):
            if self.process.poll() is not None or time.monotonic() > deadline:
                raise RuntimeError("chromium did not open its DevTools port")
            time.sleep(0.1)
        self.port = int(port_file.read_text().split("\n")[0])

    def open(self, path, width=800, height=600):
        request = urllib.request.Request(f"http://127.0.0.1:{self.port}/json/new?about:blank", method="PUT")
        with urllib.request.urlopen(request, timeout=30) as response:
            target = json.load(response)
        page = Page(target["webSocketDebuggerUrl"])
        page.target = target["id"]
        for domain in ("Page", "Runtime", "Network", "Log"):
            page.call(f"{domain}.enable")
        page.call("Emulation.setDeviceMetricsOverride", width=width, height=height, deviceScaleFactor=1, mobile=False)
        url = Path(path).resolve().as_uri()
        started, since = time.monotonic(), len(page.events)
        page.call("Page.navigate", url=url)
        page.wait_for("Page.loadEventFired", since)
        page.load_seconds = time.monotonic() - started
        page.url = url
        return page

    def close_page(self, page):
        page.socket.close()
        with urllib.request.urlopen(f"http://127.0.0.1:{self.port}/json/close/{page.target}", timeout=30):
            pass

    def close(self):
        self.process.terminate()
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        shutil.rmtree(self.profile, ignore_errors=True)
