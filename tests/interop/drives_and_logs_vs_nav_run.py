#!/usr/bin/env python3
"""python-can as the drives against nav-run, and python-can's log reader and writer against
nav-run's logs (issue #19, 1 and 2):

1. python-can's slcan bus on the master end of a pty plays the two ODrive axes of the default
   drive configuration (heartbeat, encoder estimates, the axis states, a 0.1 s watchdog) and an
   ideal motor; nav-run drives start → target over it (--bus slcan:PTY) and reaches the goal; its
   summary reports the bus health.
2. python-can's CanutilsLogReader reads nav-run's --can-log: every line, every frame equal.
3. python-can's CanutilsLogWriter writes that run again with error frames, remote frames and
   extended ids added; nav-run replays it (--bus log:), every recorded cycle sent as recorded,
   and counts the error frames; its own log of the replay has them as candump writes them, and
   python-can reads those as error frames.
"""

import math
import os
import re
import struct
import subprocess
import time

import navinterop as t

can = t.need_can()

args = t.parse_args()
bundle = t.build_bundle(args, os.path.join(args.work, "bundle"))

# --- 1. python-can as the ODrive axes ------------------------------------------------------
master, slave_path, slave_hold = t.open_pty_pair()
# python-can opens its port at construction (and writes O); the pty master has no path, so the
# bus is made on a loop:// port and then put on the master (python-can's own slcan encoding and
# decoding do the work).
bus = can.Bus(interface="slcan", channel="loop://", sleep_after_open=0)
bus.serialPortOrig = t.PtyPort(master)

MM_PER_REV = math.pi * 72.0  # config/drives-odrive.yaml: 72 mm wheels, direct drive
NODES = (0, 1)
state = {n: 1 for n in NODES}       # IDLE
error = {n: 0 for n in NODES}
velocity = {n: 0.0 for n in NODES}  # rev/s at the motor
position = {n: 0.0 for n in NODES}
last_setpoint = {n: 0.0 for n in NODES}
commands = {"set_axis_state": 0, "set_input_vel": 0, "set_controller_mode": 0}

run_log = os.path.join(args.work, "run.log")
out = os.path.join(args.work, "nav-run.out")
# The default drive configuration, but stale after 10 periods instead of 3: python's loop may
# stall for tens of ms on a busy machine, and a stale stop is not what this test is about.
drives = os.path.join(args.work, "drives.yaml")
with open("config/drives-odrive.yaml") as f:
    text = f.read()
if "stale_periods: 3" not in text:
    t.fail("config/drives-odrive.yaml has no 'stale_periods: 3'")
with open(drives, "w") as f:
    f.write(text.replace("stale_periods: 3", "stale_periods: 10"))
nav_run = t.start([args.nav_run, bundle, "--start", "400,500,0", "--goal", "target", "--bus",
                   "slcan:" + slave_path, "--drives", drives, "--can-log", run_log], out)


def send(node, cmd, data):
    bus.send(can.Message(arbitration_id=node << 5 | cmd, is_extended_id=False, data=data))


now = time.monotonic()
next_encoder = now
next_heartbeat = now
last = now
deadline = now + 60
while nav_run.poll() is None and time.monotonic() < deadline:
    m = bus.recv(0.001)
    now = time.monotonic()
    for n in NODES:
        position[n] += velocity[n] * (now - last)
    last = now
    if m is not None and not m.is_extended_id:
        node, cmd = m.arbitration_id >> 5, m.arbitration_id & 0x1F
        if node in NODES and not m.is_remote_frame:
            if cmd == 0x07:
                commands["set_axis_state"] += 1
                requested = struct.unpack_from("<I", bytes(m.data))[0]
                state[node] = 8 if requested == 8 else 1
                if requested == 8:
                    error[node] = 0
                    last_setpoint[node] = now
            elif cmd == 0x0B:
                commands["set_controller_mode"] += 1
            elif cmd == 0x0D:
                commands["set_input_vel"] += 1
                last_setpoint[node] = now
                if state[node] == 8:
                    velocity[node] = struct.unpack_from("<f", bytes(m.data))[0]
    for n in NODES:
        if state[n] == 8 and now - last_setpoint[n] > 0.1:  # the watchdog
            state[n], error[n] = 1, 0x800
        if state[n] != 8:
            velocity[n] = 0.0
    if now >= next_encoder:
        for n in NODES:
            send(n, 0x09, struct.pack("<ff", position[n], velocity[n]))
        next_encoder += 0.01
        if next_encoder < now:
            next_encoder = now + 0.01
    if now >= next_heartbeat:
        for n in NODES:
            send(n, 0x01, struct.pack("<IBBBB", error[n], state[n], 0, 0, 0))
        next_heartbeat += 0.1
code = nav_run.wait(10)
text = t.read(out)
print(text)
t.check(code == 0, f"nav-run reached the goal over python-can's drives (exit {code})")
t.check(commands["set_axis_state"] >= 2 and commands["set_input_vel"] > 100,
        f"python-can decoded nav-run's commands: {commands}")
health = re.search(r"slcan0: bus health: (\d+) frames received, (\d+) malformed, (\d+) error "
                   r"frames, (\d+) sequence gaps", text)
t.check(health is not None, "the summary has the bus health line")
t.check(int(health.group(1)) > 500 and health.group(2) == "0",
        f"frames counted, nothing malformed: {health.group(0)}")
os.close(slave_hold)

# --- 2. python-can reads nav-run's log -----------------------------------------------------
lines = [l for l in open(run_log).read().splitlines() if l]
messages = list(can.CanutilsLogReader(run_log))
t.check(len(messages) == len(lines) and len(lines) > 500,
        f"python-can read every line of nav-run's log ({len(messages)} of {len(lines)})")
for line, m in zip(lines, messages):
    stamp, channel, frame = line.split()
    ident, data = frame.split("#")
    ok = (m.channel == channel and m.arbitration_id == int(ident, 16)
          and m.is_extended_id == (len(ident) == 8) and not m.is_error_frame
          and abs(m.timestamp - float(stamp[1:-1])) < 1e-6
          and (m.is_remote_frame or bytes(m.data).hex().upper() == data))
    if not ok:
        t.fail(f"python-can read '{line}' as {m}")
print("ok: every frame python-can read equals the line")

# --- 3. python-can writes it again, with error frames, remote frames, extended ids ---------
replay_in = os.path.join(args.work, "python-can.log")
added = {"error": 0, "remote": 0, "extended": 0}
with can.CanutilsLogWriter(replay_in) as writer:
    for k, m in enumerate(messages):
        writer.on_message_received(m)
        if k % 97 == 50:
            # Between two recorded frames, on the drives' side of the bus: traffic nav-run must
            # take in its stride (not its nodes' ids, not its commands).
            ts = m.timestamp
            writer.on_message_received(can.Message(timestamp=ts, is_error_frame=True,
                                                   channel=m.channel))
            writer.on_message_received(can.Message(timestamp=ts, arbitration_id=0x7E5,
                                                   is_remote_frame=True, dlc=8,
                                                   channel=m.channel))
            writer.on_message_received(can.Message(timestamp=ts, arbitration_id=0x18FF0001,
                                                   is_extended_id=True, data=[1, 2, 3],
                                                   channel=m.channel))
            added["error"] += 1
            added["remote"] += 1
            added["extended"] += 1
written = open(replay_in).read()
t.check(written.count("20000080#") == added["error"] and added["error"] > 3,
        f"python-can wrote {added['error']} error frames as 20000080#")
replay_log = os.path.join(args.work, "replay.log")
r = subprocess.run([args.nav_run, bundle, "--start", "400,500,0", "--goal", "target", "--bus",
                    "log:" + replay_in, "--drives", drives, "--can-log", replay_log],
                   capture_output=True, text=True, timeout=120)
print(r.stdout + r.stderr)
t.check(r.returncode == 0, f"nav-run replays python-can's log (exit {r.returncode})")
m = re.search(r"replay: (\d+) of (\d+) recorded cycles sent as recorded \((\d+) of (\d+) frames "
              r"differ, (\d+) recorded frames not sent\)", r.stdout)
t.check(m is not None and m.group(1) == m.group(2) and m.group(3) == "0" and m.group(5) == "0",
        "every recorded cycle sent as recorded: " + (m.group(0) if m else "no replay line"))
h = re.search(r"bus health: (\d+) frames received, (\d+) malformed, (\d+) error frames",
              r.stdout)
t.check(h is not None and int(h.group(3)) == added["error"],
        f"the replay counts the {added['error']} error frames: " + (h.group(0) if h else "none"))
replayed = list(can.CanutilsLogReader(replay_log))
t.check(sum(1 for x in replayed if x.is_error_frame) == added["error"],
        "nav-run's log of the replay has the error frames, read by python-can as error frames")
t.check(sum(1 for x in replayed if x.is_remote_frame and x.arbitration_id == 0x7E5)
        == added["remote"], "and the remote frames")
t.check(sum(1 for x in replayed if x.is_extended_id and x.arbitration_id == 0x18FF0001)
        == added["extended"], "and the extended ids")
print("PASS")
