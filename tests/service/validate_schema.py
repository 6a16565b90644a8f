#!/usr/bin/env python3
"""Checks nav-run --serve against docs/service.schema.json: the commands below validate (and the
bad ones do not), every line the service sends back validates, and so does every line of a
`nav-cmd watch` log. Usage: validate_schema.py PORT SCHEMA [WATCH_LOG]"""
import json, socket, sys, time

try:
    import jsonschema
except ImportError:
    sys.exit("python3-jsonschema is missing: run scripts/setup.sh")

port, schema_path = int(sys.argv[1]), sys.argv[2]
schema = json.load(open(schema_path))
jsonschema.Draft7Validator.check_schema(schema)
defs = schema["definitions"]
def validator(name):
    return jsonschema.Draft7Validator(dict(defs[name], definitions=defs))
commands, events = validator("command"), validator("event")

good = [{"cmd": "hello", "id": 1}, {"cmd": "status", "id": 2},
        {"cmd": "goto", "id": 3, "goal": [1800, 700], "shape": "default", "tolerance_mm": 20},
        {"cmd": "set_shape", "id": 4, "shape": "wings"}, {"cmd": "cancel", "id": 5, "goal_id": 99},
        {"cmd": "side", "id": 6, "side": "A"}, {"cmd": "start", "id": 7}]
bad = [{"cmd": "goto", "id": 8, "goal": [1, 2, 3, 4]}, {"cmd": "fly", "id": 9},
       {"cmd": "goto", "id": 10, "goal": "target", "speed": 3}, {"cmd": "status"}]
for c in good:
    commands.validate(c)
for c in bad:
    if commands.is_valid(c):
        sys.exit("the schema accepts a bad command: %r" % c)

sock = socket.create_connection(("127.0.0.1", port))
sock.settimeout(20)
lines = sock.makefile("r")
checked = 0
def check(line):
    global checked
    event = json.loads(line)
    errors = sorted(events.iter_errors(event), key=str)
    if errors:
        sys.exit("not in the schema: %s\n  %s" % (line.strip(), errors[0].message))
    checked += 1
    return event
check(lines.readline())  # hello
for c in good + bad:
    sock.sendall((json.dumps(c) + "\n").encode())
sock.sendall(b"not json\n")
replies, reached, end = 0, False, time.time() + 20
while time.time() < end and not (reached and replies >= len(good) + len(bad)):
    event = check(lines.readline())
    if event["event"] in ("accepted", "rejected", "status", "hello"):
        replies += 1
    reached = reached or (event["event"] in ("reached", "failed") and event.get("id") == 3)
if not reached:
    sys.exit("goal 3 did not end")
if len(sys.argv) > 3:
    for line in open(sys.argv[3]):
        check(line)
print("schema: %d lines from the service valid, %d good and %d bad commands as expected"
      % (checked, len(good), len(bad)))
