"""The alarm bit names, read from their one source, firmware/app/alarms.hpp (the Alarm enum's
values and alarm_name()'s strings), so no script keeps its own copy. Standard library only."""
import os
import re

HEADER = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "firmware", "app",
                      "alarms.hpp")


def alarm_names(header=HEADER):
    """List of names by bit number (firmware/app/alarms.hpp)."""
    with open(header) as f:
        text = f.read()
    values = {m.group(1): int(m.group(2)) for m in re.finditer(r"^\s*(k\w+) = (\d+)", text, re.M)}
    # Only alarm_name()'s body: other switches over Alarm (alarm_unit_kind()) return other words.
    start = text.find("alarm_name(Alarm a)")
    body = text[start:text.find("\n}\n", start)] if start >= 0 else ""
    names = {m.group(1): m.group(2)
             for m in re.finditer(r"case Alarm::(k\w+):\s*return \"(\w+)\";", body)}
    if not values or set(values) != set(names):
        raise RuntimeError("%s: Alarm enum and alarm_name() do not match" % header)
    out = [""] * (max(values.values()) + 1)
    for k, v in values.items():
        out[v] = names[k]
    return out
