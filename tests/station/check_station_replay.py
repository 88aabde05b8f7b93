#!/usr/bin/python3
"""dp-station's replay in a real browser (headless Chromium), on a committed HIL bus log.

    check_station_replay.py DP_STATION VESSEL_DIR LOG.xz DBC OUT_DIR

The log (tests/station/data/paper_move_hil_90s.log.xz) is 90 s of both buses of the HIL paper
move (hil.closed_loop_paper_move, plant clock 5-95 s: DP engaged, the move to 100 m N, 100 m E,
30 deg begins). Checks:
1. The page shows the replay: vessel, mode, a viewer (no login) with its command buttons off.
2. The track: played at 50x to the end, every footprint point the page holds is a position
   that the log's DpEstimatePosition frames carry at that time (decoded here independently with
   python3-canmatrix from the committed DBC), the trail covers the log, and the drawn canvas has
   the ship's fill colour at the ship's place and the trail's colour on the trail.
3. Seeking back to 20 s shows the state of that time (estimate and trail end at 20 s).
4. Refusals, each answered and counted, the station running on: a command without login (401),
   wrong passwords (401, then 429 rate-limited, also for the right password until the wait is
   over), the right password then a command (409: a replay cannot command), malformed JSON and a
   form-encoded POST (400), an oversized body (413), an unknown page (404), a flood of 300
   requests and of 20 event streams (8 served, the rest 503), a slow client.
Screenshots go to OUT_DIR. Exit 0 only if every check passed.
"""
import lzma
import math
import os
import socket
import sys
import threading
import time

import canmatrix.formats

sys.dont_write_bytecode = True
from station_browser_lib import (browser, check, finish, http, near_colour, start_station,  # noqa: E402
                                 stop_station, wait_for)


def decoded(log_text, dbc):
    """{time: (north, east)} of DpEstimatePosition and [(time, speed, angle)] of WindData."""
    db = canmatrix.formats.loadp_flat(dbc)
    fr = next(f for f in db.frames if f.name == "DpEstimatePosition")
    wind = next(f for f in db.frames if f.name == "WindData")
    wind_pgn = (wind.arbitration_id.id >> 8) & 0x3FFFF
    out = {}
    winds = []
    for line in log_text.splitlines():
        if not line.strip():
            continue
        ts, ifname, rest = line.split(" ")
        can_id, data = rest.split("#")
        if len(can_id) == 3 and int(can_id, 16) == fr.arbitration_id.id:
            sig = fr.decode(bytearray(bytes.fromhex(data)))
            out[round(float(ts.strip("()")), 6)] = (float(sig["EstNorth"].phys_value),
                                                   float(sig["EstEast"].phys_value))
        elif len(can_id) == 8 and (int(can_id, 16) >> 8) & 0x3FFFF == wind_pgn:
            sig = wind.decode(bytearray(bytes.fromhex(data)))
            winds.append((float(ts.strip("()")), float(sig["WindSpeed"].phys_value),
                          float(sig["WindAngle"].phys_value)))
    return out, sorted(winds)


def main():
    station, vessel, log_xz, dbc, out = sys.argv[1:6]
    os.makedirs(out, exist_ok=True)
    log_path = os.path.join(out, "replay.log")
    text = lzma.open(log_xz, "rt").read()
    with open(log_path, "w") as f:
        f.write(text)
    positions, winds = decoded(text, dbc)
    check(len(positions) > 800, "the log holds %d DpEstimatePosition frames" % len(positions))
    users = os.path.join(out, "users")
    if os.path.exists(users):
        os.remove(users)
    import subprocess
    r = subprocess.run([station, "passwd", "--users", users, "alice"], input="correct horse\n",
                       text=True, capture_output=True)
    check(r.returncode == 0 and oct(os.stat(users).st_mode & 0o777) == "0o600",
          "dp-station passwd made the users file, mode 600")

    p, base = start_station([station, "--vessel", vessel, "--replay", log_path, "--users", users,
                             "--speed", "1"], os.path.join(out, "station.err"))
    d = browser()
    try:
        d.get(base + "/")
        wait_for(d, "return window.dpStation.live && window.dpStation.vessel && "
                    "window.dpStation.render.ship_px", what="the first state")
        check(d.find_element("id", "vessel-name").text == "paper_ship_76m", "vessel name shown")
        check(d.find_element("id", "source").text == "REPLAY", "source shown as REPLAY")
        check(d.find_element("id", "mode").text in ("DP", "STANDBY", "DP DEGRADED"),
              "mode shown: " + d.find_element("id", "mode").text)
        check(not d.find_element("id", "engage").is_enabled(), "a viewer's Engage button is off")
        r = d.execute_script("return window.dpCommand({action: 'engage'}).then(r => r.status);")
        check(r == 401, "a command from the page without login is refused (%s)" % r)

        # 2. the track at 50x to the end
        d.execute_script("const s = document.getElementById('replay-speed'); s.value = '50';"
                         "s.dispatchEvent(new Event('change'));")
        wait_for(d, "const r = window.dpStation.live.replay; return r.time_s >= r.end_s - 0.05;",
                 timeout_s=30, what="the end of the replay")
        time.sleep(1.5)  # one more full event (trail and trends)
        st = d.execute_script("return window.dpStation;")
        trail = st["history"]["trail"]
        matched = 0
        worst = 0.0
        for t, n, e, _ in trail:
            ref = positions.get(round(t, 6))
            if ref is not None:
                matched += 1
                worst = max(worst, abs(ref[0] - n), abs(ref[1] - e))
        check(len(trail) >= 80, "footprint trail has %d points over 90 s" % len(trail))
        check(matched == len(trail), "every trail point is a logged estimate at its time "
              "(%d of %d matched)" % (matched, len(trail)))
        check(worst <= 0.0015, "trail equals the decoded positions within the DBC's 1 mm "
              "(worst %.4f m)" % worst)
        last_t = max(positions)
        check(trail[-1][0] >= last_t - 1.1, "the trail reaches the end of the log (%.2f s, log %.2f s)"
              % (trail[-1][0], last_t))
        ln, le = positions[last_t]
        est = st["live"]["estimate"]
        check(abs(est["north_m"] - ln) < 0.002 and abs(est["east_m"] - le) < 0.002,
              "the estimate shown is the log's last (%.3f, %.3f) vs (%.3f, %.3f)"
              % (est["north_m"], est["east_m"], ln, le))
        rend = st["render"]
        W = d.execute_script("return document.getElementById('plan-view').width;")
        H = d.execute_script("return document.getElementById('plan-view').height;")
        ex = W / 2 + (le - rend["center_e"]) * rend["scale_px_per_m"]
        ey = H / 2 - (ln - rend["center_n"]) * rend["scale_px_per_m"]
        check(abs(ex - rend["ship_px"][0]) < 1 and abs(ey - rend["ship_px"][1]) < 1,
              "ship drawn where the log puts her: (%.1f, %.1f) px, expected (%.1f, %.1f)"
              % (rend["ship_px"][0], rend["ship_px"][1], ex, ey))
        check(near_colour(d, "plan-view", ex, ey, (244, 244, 244)),
              "the canvas has the ship's fill at her position")
        mid = rend["trail_px"][len(rend["trail_px"]) // 4]
        check(near_colour(d, "plan-view", mid[0], mid[1], (79, 195, 247), tol=60),
              "the canvas has the trail's colour on the trail")
        sp = rend["setpoint_px"]
        check(sp is not None and near_colour(d, "plan-view", sp[0], sp[1], (255, 209, 102), tol=60),
              "the setpoint is drawn")
        # wind from the log's sensor bus: the last WindData, drawn as an arrow
        wt, ws, wa = winds[-1]
        wl = st["live"]["wind"]
        check(wl["valid"] and abs(wl["speed_m_s"] - ws) < 0.006 and
              abs(math.radians(wl["angle_deg"]) - wa) < 2e-4,
              "the wind shown is the log's last WindData: %.2f m/s at %.1f deg (log %.2f, %.1f)"
              % (wl["speed_m_s"], wl["angle_deg"], ws, math.degrees(wa)))
        check(abs(wl["from_north_deg"] - (math.degrees(wa) + est["heading_deg"]) % 360.0) < 0.05,
              "apparent wind turned to north with the heading: from %.1f deg" % wl["from_north_deg"])
        wc = rend.get("wind", {}).get("center_px")
        check(wc is not None and near_colour(d, "plan-view", wc[0], wc[1], (216, 224, 232), tol=30,
                                             radius=3),
              "the wind arrow is drawn")
        d.save_screenshot(os.path.join(out, "replay_end.png"))
        check(d.execute_script("return window.dpStation.history.trends.time_s.length") >= 80,
              "trends hold the replayed minute and a half")

        # 3. seek back to 20 s into the log
        start_s = st["live"]["replay"]["start_s"]
        s, _, _ = http(base, "POST", "/api/replay", {"paused": True, "time_s": start_s + 20.0})
        check(s == 200, "pause and seek accepted")
        wait_for(d, "const r = window.dpStation.live.replay; return Math.abs(r.time_s - %f) < 0.2 "
                    "&& window.dpStation.history.trail.length > 0 && "
                    "window.dpStation.history.trail.at(-1)[0] <= %f;" % (start_s + 20.0, start_s + 20.05),
                 timeout_s=10, what="the seek")
        time.sleep(1.2)
        st = d.execute_script("return window.dpStation;")
        check(st["history"]["trail"][-1][0] <= start_s + 20.05 and
              st["live"]["estimate"]["time_s"] <= start_s + 20.05,
              "after the seek the page shows 20 s into the log (estimate at %.2f s)"
              % st["live"]["estimate"]["time_s"])

        # 4. refusals
        for i in range(3):
            s, body, _ = http(base, "POST", "/api/login", {"user": "alice", "password": "wrong%d" % i})
            check(s == 401, "wrong password %d refused (%s: %s)" % (i + 1, s, body))
        s, body, hdr = http(base, "POST", "/api/login", {"user": "alice", "password": "wrong"})
        check(s == 429 and hdr.get("Retry-After") is not None,
              "the 4th wrong password at once is rate-limited (%s, Retry-After %s)"
              % (s, hdr.get("Retry-After")))
        s, _, _ = http(base, "POST", "/api/login", {"user": "alice", "password": "correct horse"})
        check(s == 429, "the right password is also refused while the wait lasts (%s)" % s)
        time.sleep(2.5)  # the lock after 3 failures is 1 s
        # log in from the page (the form), then command: a replay cannot
        d.find_element("id", "login-user").send_keys("alice")
        d.find_element("id", "login-password").send_keys("correct horse")
        d.find_element("id", "login-button").click()
        wait_for(d, "return window.dpStation.live.user === 'alice'", what="the login")
        check(d.find_element("id", "user-name").text == "alice", "logged in from the page")
        r = d.execute_script("return window.dpCommand({action: 'standby'}).then(r => [r.status, r.data.error]);")
        check(r[0] == 409, "a logged-in command on a replay is refused: %s %s" % tuple(r))
        s, body, _ = http(base, "POST", "/api/login", raw=b"{not json")
        check(s == 400, "malformed JSON refused (%s)" % s)
        s, body, _ = http(base, "POST", "/api/login", raw=b"user=alice&password=x",
                          headers={"Content-Type": "application/x-www-form-urlencoded"})
        check(s == 400, "a form-encoded POST refused (%s)" % s)
        s, body, _ = http(base, "POST", "/api/command", raw=b"{" + b" " * 20000 + b"}")
        check(s == 413, "an oversized body refused (%s)" % s)
        s, body, _ = http(base, "GET", "/etc/passwd")
        check(s == 404, "an unknown page refused (%s)" % s)
        s, body, _ = http(base, "POST", "/api/replay", {"speed": 500})
        check(s == 400, "a replay speed of 500 refused (%s: %s)" % (s, body))

        # floods: 300 requests from 6 threads, then 20 event streams at once
        results = []

        def hammer():
            for _ in range(50):
                results.append(http(base, "GET", "/api/state")[0])
        threads = [threading.Thread(target=hammer) for _ in range(6)]
        [t.start() for t in threads]
        [t.join() for t in threads]
        check(len(results) == 300 and all(s == 200 for s in results),
              "300 requests in a flood all answered (%d ok)" % sum(1 for s in results if s == 200))
        host, port = base.split("//")[1].split(":")
        socks = []
        codes = []
        for _ in range(20):
            c = socket.create_connection((host, int(port)), timeout=5)
            c.sendall(b"GET /api/events HTTP/1.1\r\nHost: x\r\n\r\n")
            socks.append(c)
        for c in socks:
            try:
                codes.append(int(c.recv(64).split(b" ")[1]))
            except (socket.timeout, IndexError, ValueError):
                codes.append(0)
        served = sum(1 for c in codes if c == 200)
        # the page's own stream is one of the 8
        check(served <= 8 and served >= 6 and codes.count(503) == 20 - served,
              "20 event streams: %d served, %d refused with 503" % (served, codes.count(503)))
        slow = socket.create_connection((host, int(port)), timeout=10)
        slow.sendall(b"POST /api/login HTTP/1.1\r\nHost: x\r\nContent-Length: 100\r\n\r\n{")
        for c in socks:
            c.close()
        s, body, _ = http(base, "GET", "/api/state")
        check(s == 200, "the station answers while a slow client holds a request open")
        slow.close()
        time.sleep(0.5)
        s, body, _ = http(base, "GET", "/api/state")
        c = body["station_counters"]
        check(c["unauthorised"] >= 4 and c["rate_limited"] >= 2 and c["bad_request"] >= 3 and
              c["too_large"] >= 1 and c["not_found"] >= 1 and c["event_clients_refused"] >= 12 and
              c["conflict"] >= 1,
              "every refusal is counted: %s" % c)
        check(p.poll() is None, "the station is still running")
        d.save_screenshot(os.path.join(out, "replay_logged_in.png"))
    finally:
        d.quit()
        rc, stdout = stop_station(p)
    check(rc == 0, "dp-station stops cleanly on SIGTERM (exit %s): %s" % (rc, stdout.strip()))
    finish()


if __name__ == "__main__":
    main()
