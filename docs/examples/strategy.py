#!/usr/bin/env python3
"""A short match against nav-run --serve (docs/service.md). Standard library only."""
import json, socket, sys

sock = socket.create_connection(("127.0.0.1", int(sys.argv[1]) if len(sys.argv) > 1 else 5555))
lines = sock.makefile("r")
print("service:", json.loads(lines.readline())["protocol"])  # the hello
ids = iter(range(1, 1000))

def send(cmd, **fields):
    cmd_id = next(ids)
    sock.sendall((json.dumps({"cmd": cmd, "id": cmd_id, **fields}) + "\n").encode())
    return cmd_id

def wait(cmd_id, *events):  # the first of `events` about cmd_id (progress is skipped)
    for line in lines:
        event = json.loads(line)
        if event.get("id") == cmd_id and event["event"] in events:
            return event
    sys.exit("the service closed the connection")

wait(send("start"), "accepted", "rejected")  # the match clock (with --match-s)
plan = [("target", {}), ([1800, 700], {"shape": "arm_open"}),
        ([1500, 1250, 90], {"shape": "default"}), ("start", {})]
for goal, options in plan:
    end = wait(send("goto", goal=goal, **options), "rejected", "reached", "failed")
    print(goal, end["event"], end.get("reason", ""), end.get("message", ""))
    if end["event"] != "reached":
        send("stop")  # a real strategy would pick another goal here
print(wait(send("status"), "status"))
