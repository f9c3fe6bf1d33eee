#!/usr/bin/python3
"""The browser ground station in a real browser: headless Chromium, driven over its DevTools protocol.

Usage: ground_browser.py URL SCREENSHOT.png   (URL on loopback, without a token)
Opens URL (adcs-ground serve's page, with the table and the OBC running), and prints one line per case,
"pass  browser NAME" or "FAIL  browser NAME: why":
  page-loads (the title), plots-receive-data (the sample counter and every chart's points grow),
  status-by-name (mode, estimator and health as names), out-of-range-refused-in-the-page (a 50/40 target
  refused before it is sent: the server's command count does not move), command-acknowledged (a target
  sent from the form, its acknowledgement "accepted" beside the button), screenshot (a PNG of the page).
Needs chromium and python3-websocket (tools/deps.sh); runs Chromium with --no-sandbox (as root in CI) and
its own temporary profile, on loopback only.
"""
import base64
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.request

import websocket


def ok(name):
    print(f"pass  browser {name}", flush=True)


def bad(name, why):
    print(f"FAIL  browser {name}: {why}", flush=True)


class Page:
    def __init__(self, ws_url):
        self.ws = websocket.create_connection(ws_url, timeout=30)
        self.next_id = 0

    def call(self, method, **params):
        self.next_id += 1
        self.ws.send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            msg = json.loads(self.ws.recv())
            if msg.get("id") == self.next_id:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return msg.get("result", {})

    def js(self, expr):
        r = self.call("Runtime.evaluate", expression=expr, returnByValue=True, awaitPromise=True)
        if "exceptionDetails" in r:
            raise RuntimeError(f"{expr}: {r['exceptionDetails'].get('text')}")
        return r["result"].get("value")

    def text(self, element_id):
        return self.js(f"document.getElementById('{element_id}').textContent")

    def wait(self, expr, seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            try:
                if self.js(expr):
                    return True
            except RuntimeError:
                pass
            time.sleep(0.25)
        return False


def status(base):
    with urllib.request.urlopen(base + "status", timeout=5) as r:
        return json.loads(r.read())


def main():
    url, shot = sys.argv[1], sys.argv[2]
    base = url.split("?")[0]
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        bad("page-loads", "no chromium (tools/deps.sh installs it)")
        return 0
    profile = tempfile.mkdtemp(prefix="adcs-browser.")
    port = 9223
    proc = subprocess.Popen([chromium, "--headless=new", "--no-sandbox", "--disable-gpu", "--no-first-run",
                             "--disable-background-networking", "--disable-component-update", "--disable-sync",
                             f"--user-data-dir={profile}", f"--remote-debugging-port={port}",
                             "--window-size=1400,1000", "about:blank"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        ws_url = None
        for _ in range(80):
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/json", timeout=2) as r:
                    pages = [p for p in json.loads(r.read()) if p.get("type") == "page"]
                if pages:
                    ws_url = pages[0]["webSocketDebuggerUrl"]
                    break
            except OSError:
                pass
            time.sleep(0.25)
        if ws_url is None:
            bad("page-loads", "Chromium's DevTools did not come up")
            return 0
        page = Page(ws_url)
        page.call("Page.enable")
        page.call("Page.navigate", url=url)
        if page.wait("document.title === 'libadcs ground station'", 20):
            ok("page-loads")
        else:
            bad("page-loads", "no page titled 'libadcs ground station'")
            return 0
        n0 = page.js("Number(document.getElementById('samples').textContent)") or 0
        grew = page.wait(f"Number(document.getElementById('samples').textContent) > {n0} + 20", 30)
        points = page.js("typeof Chart === 'undefined' ? null : "
                         "['c_att','c_err','c_rate','c_wheel','c_mag','c_gyro','c_com']"
                         ".map(id => Chart.getChart(id).data.datasets[0].data.length)")
        if grew and points and all(p > 0 for p in points):
            ok(f"plots-receive-data-{'-'.join(str(p) for p in points)}")
        else:
            bad("plots-receive-data", f"samples grew: {grew}; points per chart: {points}")
        mode = page.js("document.getElementById('mode').textContent")
        est = page.js("document.getElementById('estimator').textContent")
        health = page.js("document.getElementById('health').textContent")
        if mode in ("point", "rate_damp", "standby", "safe", "balance") and est in ("svd_ekf", "mekf", "conv_ekf") \
                and "gyro_ok" in health:
            ok("status-by-name")
        else:
            bad("status-by-name", f"mode '{mode}', estimator '{est}', health '{health}'")
        sent0 = status(base)["commands"]
        page.js("document.getElementById('in_roll').value = 50; document.getElementById('in_pitch').value = 40;"
                "document.getElementById('b_target').click()")
        refused = page.wait("document.getElementById('ack-target').textContent.startsWith('refused here')", 5)
        time.sleep(0.5)
        sent1 = status(base)["commands"]
        if refused and sent0 == sent1:
            ok("out-of-range-refused-in-the-page")
        else:
            bad("out-of-range-refused-in-the-page", f"ack '{page.text('ack-target')}', commands {sent0} -> {sent1}")
        page.js("document.getElementById('in_roll').value = 20; document.getElementById('in_pitch').value = -10;"
                "document.getElementById('in_yaw').value = 45; document.getElementById('b_target').click()")
        if page.wait("document.getElementById('ack-target').textContent.startsWith('accepted')", 15):
            ok("command-acknowledged")
        else:
            bad("command-acknowledged", f"ack '{page.text('ack-target')}'")
        time.sleep(2.0)  # the target in the plots
        png = base64.b64decode(page.call("Page.captureScreenshot", format="png")["data"])
        with open(shot, "wb") as f:
            f.write(png)
        if len(png) > 10000 and png[:8] == b"\x89PNG\r\n\x1a\n":
            ok("screenshot")
        else:
            bad("screenshot", f"{len(png)} bytes")
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
        shutil.rmtree(profile, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
