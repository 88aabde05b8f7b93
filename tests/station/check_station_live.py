#!/usr/bin/python3
"""dp-station on a live control bus, driven in headless Chromium (issue 18).

    check_station_live.py URL OUT_DIR        (password in $DP_STATION_PASSWORD, user 'operator')

Run by tests/hil/closed_loop/run_station_live.sh while dpfw, dp-plant-node and dp-station run
in the HIL VM (condition 2, real time; bow tunnel 1 trips at 90 s plant time). Checks, in order:
1. The page shows dpfw alive in STANDBY with an estimate; a viewer's command is refused (401).
2. A wrong password is refused; the operator logs in from the form.
3. Engage DP from the page: confirmed by dpfw (DpStatus DP), shown in the command log.
4. A setpoint 10 m north of the estimate from the form (offset): confirmed by dpfw's echo.
5. The ship moves: the estimate goes 5 m north within 150 s, and the rendered plan view has the
   ship's fill at the drawn ship, which has come nearer the drawn setpoint by the move.
6. The thruster trip raises thruster_fault (alarm): acknowledged from the page's Ack button,
   confirmed by dpfw's alert event.
7. After logging out a command is refused (401).
Screenshots in OUT_DIR (live_*.png). Exit 0 only if every check passed.
"""
import math
import os
import sys
import time

sys.dont_write_bytecode = True
from station_browser_lib import browser, check, finish, near_colour, wait_for  # noqa: E402


def live(d):
    return d.execute_script("return window.dpStation.live;")


def last_command(d):
    cmds = live(d)["commands"]
    return cmds[0] if cmds else None


def wait_command(d, what, after_id, timeout_s=40):
    """Waits until a command newer than after_id is no longer pending; its record."""
    deadline = time.time() + timeout_s
    c = None
    while time.time() < deadline:
        c = last_command(d)
        if c and c["id"] > after_id and c["state"] != "pending":
            return c
        time.sleep(0.2)
    return c or {"state": "none", "detail": "no command recorded", "text": what}


def main():
    url, out = sys.argv[1:3]
    password = os.environ["DP_STATION_PASSWORD"]
    os.makedirs(out, exist_ok=True)
    d = browser()
    try:
        d.get(url + "/")
        wait_for(d, "const l = window.dpStation.live; return l && l.dpfw.alive && l.estimate.valid "
                    "&& l.status.valid;", timeout_s=60, what="dpfw's status and estimate")
        L = live(d)
        check(L["source"] == "live" and L["can_command"], "a live station holding the operator key")
        check(L["status"]["mode"] == "STANDBY", "dpfw in STANDBY (%s)" % L["status"]["mode"])
        check(L["dpfw"]["version"] is not None, "dpfw's version shown: %s" % L["dpfw"]["version"])
        check(not d.find_element("id", "engage").is_enabled(), "a viewer's Engage button is off")
        r = d.execute_script("return window.dpCommand({action: 'engage'}).then(r => r.status);")
        check(r == 401, "a viewer's command is refused (%s)" % r)

        d.find_element("id", "login-user").send_keys("operator")
        d.find_element("id", "login-password").send_keys("not the password")
        d.find_element("id", "login-button").click()
        wait_for(d, "return document.getElementById('message').textContent.startsWith('login "
                    "refused');", timeout_s=30, what="the refusal")
        check("401" in d.find_element("id", "message").text, "a wrong password is refused: " +
              d.find_element("id", "message").text)
        d.find_element("id", "login-user").clear()
        d.find_element("id", "login-user").send_keys("operator")
        d.find_element("id", "login-password").send_keys(password)
        d.find_element("id", "login-button").click()
        wait_for(d, "return window.dpStation.live.user === 'operator';", what="the login")
        check(d.find_element("id", "engage").is_enabled(), "logged in: Engage is on")
        env = live(d)["environment"]
        rend = d.execute_script("return window.dpStation.render;")
        check(env["valid"] and env["towards_deg"] is not None and "environment" in rend,
              "the observer's bias (DpEnvironment) drawn: %.1f kN towards %s deg"
              % (env["force_kN"], env["towards_deg"]))
        wind = live(d)["wind"]
        check(wind["valid"] and wind["speed_m_s"] > 0.5 and wind["from_north_deg"] is not None,
              "wind from the sensor bus: %s m/s from %s deg" % (wind["speed_m_s"],
                                                               wind["from_north_deg"]))

        d.find_element("id", "engage").click()
        c = wait_command(d, "engage", 0)
        check(c["state"] == "confirmed" and c["user"] == "operator",
              "engage from the page confirmed: %s (%s)" % (c["text"], c["detail"]))
        wait_for(d, "return window.dpStation.live.status.mode.startsWith('DP');", what="DP mode")
        check(d.find_element("id", "mode").text.startswith("DP"), "the page shows DP")
        d.save_screenshot(os.path.join(out, "live_engaged.png"))

        time.sleep(3)  # a few seconds of station keeping at the engage point
        L = live(d)
        n0 = L["estimate"]["north_m"]
        d.execute_script("document.getElementById('sp-kind').value = 'offset';")
        for field, value in (("sp-north", "10"), ("sp-east", "0"), ("sp-heading", "0")):
            e = d.find_element("id", field)
            e.clear()
            e.send_keys(value)
        last = last_command(d)["id"]
        d.find_element("id", "send-setpoint").click()
        c = wait_command(d, "setpoint", last)
        check(c["state"] == "confirmed" and c["action"] == "offset", "the 10 m move from the page confirmed: %s (%s)"
              % (c["text"], c["detail"]))
        time.sleep(1.5)
        r0 = d.execute_script("return window.dpStation.render;")
        gap0 = math.dist(r0["ship_px"], r0["setpoint_px"]) / r0["scale_px_per_m"]
        check(8.0 <= gap0 <= 12.0, "drawn: the ship %.1f m from the new setpoint" % gap0)
        moved = False
        deadline = time.time() + 150
        while time.time() < deadline and not moved:
            moved = live(d)["estimate"]["north_m"] >= n0 + 5.0
            time.sleep(0.5)
        L = live(d)
        check(moved, "the ship moved north: %.2f m -> %.2f m" % (n0, L["estimate"]["north_m"]))
        time.sleep(1.2)
        r1 = d.execute_script("return window.dpStation.render;")
        gap1 = math.dist(r1["ship_px"], r1["setpoint_px"]) / r1["scale_px_per_m"]
        check(gap1 <= gap0 - 4.0, "drawn: the ship came nearer the setpoint (%.1f m -> %.1f m)"
              % (gap0, gap1))
        check(near_colour(d, "plan-view", r1["ship_px"][0], r1["ship_px"][1], (244, 244, 244)),
              "the canvas has the ship's fill at the drawn ship")
        trail = d.execute_script("return window.dpStation.history.trail;")
        check(max(p[1] for p in trail) - min(p[1] for p in trail) >= 5.0,
              "the footprint trail shows the move (%d points)" % len(trail))
        d.save_screenshot(os.path.join(out, "live_moved.png"))

        # 6. the trip's alarm, acknowledged from the page
        wait_for(d, "return window.dpStation.live.alerts.some(a => a.name === 'thruster_fault' "
                    "&& !a.acknowledged && a.state.startsWith('active'));",
                 timeout_s=150, what="the thruster_fault alarm")
        alert = [a for a in live(d)["alerts"] if a["name"] == "thruster_fault"][0]
        check(alert["priority"] == "alarm", "thruster_fault raised as an alarm on %s"
              % alert["unit_text"])
        d.save_screenshot(os.path.join(out, "live_alert.png"))
        button = None
        for row in d.find_elements("css selector", "#alerts tbody tr"):
            if "thruster_fault" in row.text:
                button = row.find_element("css selector", "button")
        check(button is not None and button.is_enabled(), "its Ack button is on")
        last = last_command(d)["id"]
        button.click()  # the row stays the same element while the alert's state is unchanged
        c = wait_command(d, "ack", last)
        check(c["state"] == "confirmed" and c["action"] == "ack", "the acknowledgement confirmed: %s (%s)"
              % (c["text"], c["detail"]))
        wait_for(d, "return window.dpStation.live.alerts.some(a => a.name === 'thruster_fault' "
                    "&& a.acknowledged);", timeout_s=20, what="the acknowledged state")
        check(True, "the page shows thruster_fault acknowledged")

        d.find_element("id", "logout-button").click()
        wait_for(d, "return window.dpStation.live.user === null;", what="the logout")
        r = d.execute_script("return window.dpCommand({action: 'standby'}).then(r => r.status);")
        check(r == 401, "after logout a command is refused (%s)" % r)
        check(live(d)["status"]["mode"].startswith("DP"), "and dpfw is still in DP")
        d.save_screenshot(os.path.join(out, "live_end.png"))
    finally:
        d.quit()
    finish()


if __name__ == "__main__":
    main()
