#!/usr/bin/env python3
"""python-can's slcan interface (the host) against nav-sim's SLCAN adapter on a pty, with
nav-sim's ODrive axes behind it (issue #19, 3): version and serial number queries answered,
the axes enabled and driven by python-can's frames, feedback and heartbeats back, the drives'
watchdog, no frames while the channel is closed; then the raw Lawicel exchange (CR, BELL, z/Z,
Fxx) with pyserial, and nav-sim's report of it."""

import os
import struct
import time

import navinterop as t

can = t.need_can()
import serial  # noqa: E402

args = t.parse_args()
link = os.path.join(args.work, "slcan0")
out = os.path.join(args.work, "nav-sim.out")
sim = t.start([args.nav_sim, "maps/eurobot.yaml", "--bus", "slcan:pty", "--pty-link", link,
               "--start", "400,500,0", "--duration-s", "60"], out)
t.wait_for_text(out, r"nav-sim: ready", 20, sim)

bus = can.Bus(interface="slcan", channel=link, bitrate=250000, sleep_after_open=0)
t.check(bus.get_version(1.0) == (10, 13), "V answered: hardware 10, software 13")
t.check(bus.get_serial_number(1.0) == "NS01", "N answered: serial number NS01")


def msg(node, cmd, data=b"", rtr=False):
    return can.Message(arbitration_id=node << 5 | cmd, is_extended_id=False, data=data,
                       is_remote_frame=rtr, dlc=0 if rtr else len(data))


heartbeat = {}
encoder = {}


def take(m):
    if m is None or m.is_extended_id or m.is_error_frame:
        return
    node, cmd = m.arbitration_id >> 5, m.arbitration_id & 0x1F
    if cmd == 0x01:
        heartbeat[node] = struct.unpack_from("<IB", bytes(m.data))
    elif cmd == 0x09:
        encoder[node] = struct.unpack_from("<ff", bytes(m.data))


def run_for(seconds, setpoint=None):
    end = time.monotonic() + seconds
    next_send = 0.0
    while time.monotonic() < end:
        if setpoint is not None and time.monotonic() >= next_send:
            for node in (0, 1):
                bus.send(msg(node, 0x0D, struct.pack("<ff", setpoint, 0.0)))
            next_send = time.monotonic() + 0.02
        take(bus.recv(0.005))


# Enable both axes: velocity control, passthrough, closed loop.
for node in (0, 1):
    bus.send(msg(node, 0x0B, struct.pack("<II", 2, 1)))
    bus.send(msg(node, 0x07, struct.pack("<I", 8)))
run_for(1.0, setpoint=0.0)
t.check(all(heartbeat.get(n, (0, 0))[1] == 8 for n in (0, 1)),
        f"both axes report CLOSED_LOOP_CONTROL in their heartbeat: {heartbeat}")
run_for(1.5, setpoint=1.0)
t.check(all(0.8 < encoder[n][1] < 1.2 for n in (0, 1)),
        f"encoder estimates follow the 1 rev/s setpoint: {encoder}")
pos = encoder[1][0]
# A remote request and an extended frame go through the adapter (answered z / Z).
bus.send(msg(1, 0x09, rtr=True))
bus.send(can.Message(arbitration_id=0x18FF0001, is_extended_id=True, data=[1, 2, 3]))
run_for(0.3, setpoint=1.0)
t.check(encoder[1][0] > pos, "the wheel turns")
# Setpoints stop: each axis's watchdog disarms it (IDLE, WATCHDOG_TIMER_EXPIRED 0x800).
stopped = time.monotonic()
while time.monotonic() < stopped + 1.0 and not all(
        heartbeat.get(n, (0, 8))[1] == 1 for n in (0, 1)):
    take(bus.recv(0.005))
t.check(all(heartbeat[n] == (0x800, 1) for n in (0, 1)),
        f"the watchdog disarmed both axes: {heartbeat}")
t.check(time.monotonic() - stopped < 0.35,
        f"within the 0.1 s watchdog plus a heartbeat period ({time.monotonic() - stopped:.3f} s)")

# Channel closed: the adapter forwards nothing until it is opened again.
bus.close()
time.sleep(0.05)
bus.flush()
got = [bus.recv(0.05) for _ in range(6)]
t.check(all(m is None for m in got), "nothing arrives while the channel is closed")
bus.open()
m = None
end = time.monotonic() + 1.0
while m is None and time.monotonic() < end:
    m = bus.recv(0.1)
t.check(m is not None, "frames again once it is open")
bus.shutdown()  # sends C

# The raw exchange, as the Lawicel CANUSB manual has it.
ser = serial.Serial(link, timeout=0.5)
time.sleep(0.1)
ser.reset_input_buffer()  # the CR that answered python-can's closing C
buffer = b""


def reply_to(command):
    """Writes a command; returns the first reply that is not a forwarded frame."""
    global buffer
    ser.write(command + b"\r")
    end = time.monotonic() + 1.0
    while time.monotonic() < end:
        for i, c in enumerate(buffer):
            if c in (0x0D, 0x07):
                line, buffer = buffer[:i + 1], buffer[i + 1:]
                if line[:1] in (b"t", b"T", b"r", b"R"):
                    break  # a drive's frame, not the reply
                return line
        else:
            buffer += ser.read(1)
    return buffer


t.check(reply_to(b"V") == b"V1013\r", "V → V1013 CR")
t.check(reply_to(b"t0011AA") == b"\a", "a frame while closed → BELL")
t.check(reply_to(b"S5") == b"\r", "S5 while closed → CR")
t.check(reply_to(b"Z0") == b"\r", "Z0 → CR")
t.check(reply_to(b"O") == b"\r", "O → CR")
t.check(reply_to(b"O") == b"\a", "O while open → BELL")
t.check(reply_to(b"S6") == b"\a", "S6 while open → BELL")
t.check(reply_to(b"t7E51AA") == b"z\r", "standard frame → z CR")
t.check(reply_to(b"T18FF0001201FF") == b"Z\r", "extended frame → Z CR")
t.check(reply_to(b"r7E58") == b"z\r", "remote request → z CR")
t.check(reply_to(b"F") == b"F00\r", "F → F00 CR")
t.check(reply_to(b"Q") == b"\a", "an unknown command → BELL")
t.check(reply_to(b"C") == b"\r", "C → CR")
ser.close()

code = t.stop(sim)
text = t.read(out)
print(text)
t.check(code == 0, "nav-sim exits 0 on SIGTERM")
t.check("SLCAN channel opened by the host" in text, "nav-sim reports the channel opening")
t.check("malformed input dropped: SLCAN command not understood" in text,
        "nav-sim reports the first malformed input with its reason")
t.check("slcan0: bus health: " in text and ", 1 malformed (first: SLCAN command not understood)"
        in text, "nav-sim's bus health line counts it")
print("PASS")
