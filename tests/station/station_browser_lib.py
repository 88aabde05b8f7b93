"""Shared pieces of dp-station's browser tests (run under Debian's /usr/bin/python3 with
python3-selenium, chromium and chromium-driver): starting the station, a headless Chromium on
Debian's chromedriver, HTTP requests beside the browser, and the checks' output."""
import json
import os
import re
import subprocess
import sys
import time
import urllib.error
import urllib.request

from selenium import webdriver
from selenium.webdriver.chrome.service import Service

FAILURES = []


def check(ok, what):
    print(("PASS " if ok else "FAIL ") + what, flush=True)
    if not ok:
        FAILURES.append(what)
    return ok


def finish():
    print("%d check(s) failed" % len(FAILURES) if FAILURES else "all checks passed", flush=True)
    sys.exit(1 if FAILURES else 0)


def start_station(args, log_path):
    """Starts dp-station with --port 0 and returns (process, base URL) once it listens."""
    log = open(log_path, "w")
    p = subprocess.Popen(args + ["--port", "0"], stdout=subprocess.PIPE, stderr=log, text=True)
    deadline = time.time() + 30
    while time.time() < deadline:
        line = p.stdout.readline()
        if not line:
            if p.poll() is not None:
                raise RuntimeError("dp-station exited with %s (see %s)" % (p.returncode, log_path))
            continue
        log.write(line)
        log.flush()
        m = re.search(r"(http://[0-9.]+:\d+)/", line)
        if m:
            return p, m.group(1)
    raise RuntimeError("dp-station did not start listening within 30 s")


def stop_station(p):
    p.terminate()
    try:
        out, _ = p.communicate(timeout=10)
    except subprocess.TimeoutExpired:
        p.kill()
        out, _ = p.communicate()
    return p.returncode, out


def browser(width=1400, height=1300):
    opts = webdriver.ChromeOptions()
    opts.binary_location = "/usr/bin/chromium"
    # The machine's network is closed: no background connections, no first-run or sync.
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
              "--disable-background-networking", "--disable-component-update", "--disable-sync",
              "--disable-dev-shm-usage", "--window-size=%d,%d" % (width, height)):
        opts.add_argument(a)
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=opts)


def http(base, method, path, body=None, raw=None, headers=None, cookie=None, timeout=10):
    """(status, parsed JSON or text, response headers) of one request beside the browser."""
    data = raw if raw is not None else (json.dumps(body).encode() if body is not None else None)
    h = {"Content-Type": "application/json"} if data is not None else {}
    h.update(headers or {})
    if cookie:
        h["Cookie"] = cookie
    req = urllib.request.Request(base + path, data=data, method=method, headers=h)
    try:
        with urllib.request.urlopen(req, timeout=timeout) as r:
            text = r.read().decode()
            status, hdrs = r.status, r.headers
    except urllib.error.HTTPError as e:
        text = e.read().decode()
        status, hdrs = e.code, e.headers
    try:
        return status, json.loads(text), hdrs
    except ValueError:
        return status, text, hdrs


def wait_for(driver, script, timeout_s=20, what="condition"):
    deadline = time.time() + timeout_s
    while time.time() < deadline:
        v = driver.execute_script(script)
        if v:
            return v
        time.sleep(0.1)
    note = driver.execute_script("return document.getElementById('message').textContent;")
    raise RuntimeError("timed out waiting for %s (page message: %s)" % (what, note))


def pixel(driver, canvas_id, x, y):
    """The RGBA of the canvas pixel at (x, y): what was drawn, not what the DOM says."""
    return driver.execute_script(
        "const g = document.getElementById(arguments[0]).getContext('2d');"
        "return Array.from(g.getImageData(arguments[1], arguments[2], 1, 1).data);",
        canvas_id, int(round(x)), int(round(y)))


def near_colour(driver, canvas_id, x, y, rgb, tol=40, radius=2):
    """True if a pixel within `radius` of (x, y) is within `tol` of rgb in every channel."""
    for dx in range(-radius, radius + 1):
        for dy in range(-radius, radius + 1):
            p = pixel(driver, canvas_id, x + dx, y + dy)
            if all(abs(p[i] - rgb[i]) <= tol for i in range(3)):
                return True
    return False
