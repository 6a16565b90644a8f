#!/usr/bin/env python3
"""A CANopen exchange from python-can against nav-sim's CiA 402 drives (issue #19, 4 and 6),
over nav-sim's SLCAN adapter on a pty: NMT reset and boot-up, expedited and segmented SDO
upload and download, the abort codes, the heartbeat producer (0x1017) and its NMT states, the
power state machine through SDO writes of 0x6040, the RPDO watchdog counted from entering
operation enabled (EMCY 0x8250, error register 0x11 in the EMCY and in 0x1001), the heartbeat
consumer (0x1016: EMCY 0x8130 when the host's heartbeat stops), EMCY 0x0000 on recovery.
The SDO client here is written from CiA 301, not from tablenav's code. Timing bounds leave room
for a busy machine (python's own latency adds to each)."""

import os
import struct
import time

import navinterop as t

can = t.need_can()

args = t.parse_args()
link = os.path.join(args.work, "slcan0")
out = os.path.join(args.work, "nav-sim.out")
WATCHDOG_S = 1.0  # long enough for the heartbeat-consumer part, with margin for a busy machine
sim = t.start([args.nav_sim, "maps/eurobot.yaml", "--bus", "slcan:pty", "--pty-link", link,
               "--drives", "config/drives-cia402.yaml", "--watchdog-s", str(WATCHDOG_S),
               "--start", "400,500,0", "--duration-s", "60"], out)
t.wait_for_text(out, r"nav-sim: ready", 20, sim)
bus = can.Bus(interface="slcan", channel=link, bitrate=250000, sleep_after_open=0)
NODE = 2  # config/drives-cia402.yaml: right wheel
received = []  # every frame, with python-can's receive time


def recv_until(predicate, timeout_s):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        m = bus.recv(0.01)
        if m is None:
            continue
        received.append((time.monotonic(), m))
        if predicate(m):
            return m
    return None


def send(ident, data):
    bus.send(can.Message(arbitration_id=ident, is_extended_id=False, data=bytes(data)))


def sdo(request):
    """Sends an 8-byte SDO request; returns the reply's 8 bytes (None on timeout)."""
    send(0x600 + NODE, request.ljust(8, b"\0"))
    m = recv_until(lambda m: m.arbitration_id == 0x580 + NODE, 0.5)
    return None if m is None else bytes(m.data)


def abort_of(reply):
    return struct.unpack_from("<I", reply, 4)[0] if reply and reply[0] == 0x80 else None


def upload(index, sub):
    """Expedited or segmented upload: the bytes."""
    r = sdo(struct.pack("<BHB", 0x40, index, sub))
    if r is None or r[0] == 0x80:
        return r
    if r[0] & 0x02:  # expedited
        n = 4 - ((r[0] >> 2) & 3) if r[0] & 0x01 else 4
        return r[4:4 + n]
    size = struct.unpack_from("<I", r, 4)[0]
    data, toggle = b"", 0
    while True:
        s = sdo(bytes([0x60 | toggle << 4]))
        if s is None or s[0] == 0x80:
            return s
        if (s[0] >> 4) & 1 != toggle:
            t.fail(f"upload segment toggle {s[0]:#x}, expected {toggle}")
        data += s[1:8 - ((s[0] >> 1) & 7)]
        toggle ^= 1
        if s[0] & 0x01:
            break
    if len(data) != size:
        t.fail(f"segmented upload of {index:#x}: {len(data)} bytes, initiate said {size}")
    return data


def download(index, sub, data):
    """Expedited for up to 4 bytes, else segmented; the reply (None = ok)."""
    if len(data) <= 4:
        r = sdo(struct.pack("<BHB", 0x23 | (4 - len(data)) << 2, index, sub) + data)
        return None if r and r[0] == 0x60 else r
    r = sdo(struct.pack("<BHBI", 0x21, index, sub, len(data)))
    if not r or r[0] != 0x60:
        return r
    toggle = 0
    for k in range(0, len(data), 7):
        chunk = data[k:k + 7]
        last = k + 7 >= len(data)
        r = sdo(bytes([toggle << 4 | (7 - len(chunk)) << 1 | last]) + chunk)
        if not r or r[0] != (0x20 | toggle << 4):
            return r
        toggle ^= 1
    return None


def u32(b):
    return struct.unpack("<I", b.ljust(4, b"\0"))[0]


# NMT: reset the node; it boots up (heartbeat 0x700+n, state 0) into pre-operational.
send(0x000, [0x81, NODE])
boot = recv_until(lambda m: m.arbitration_id == 0x700 + NODE, 1.0)
t.check(boot is not None and bytes(boot.data) == b"\x00", "NMT reset node → boot-up message")

# Identity and strings: expedited and segmented uploads.
t.check(u32(upload(0x1000, 0)) == 0x00020192, "0x1000 device type: CiA 402 servo")
t.check(u32(upload(0x1018, 1)) == 0x4E415653, "0x1018:01 vendor id")
t.check(u32(upload(0x1018, 4)) == 0x1000 + NODE, "0x1018:04 serial number")
t.check(upload(0x1008, 0) == b"nav-sim CiA 402 drive", "0x1008 device name, segmented upload")
t.check(upload(0x1009, 0) == b"1.0", "0x1009 hardware version, expedited (3 bytes)")
# Segmented download of a string, read back segmented; a short one expedited.
label = b"right wheel, table 3"
t.check(download(0x2000, 0, label) is None, "segmented download of 20 bytes to 0x2000")
t.check(upload(0x2000, 0) == label, "read back by segmented upload")
t.check(download(0x2000, 0, b"abc") is None and upload(0x2000, 0) == b"abc",
        "expedited download and upload of 3 bytes")

# Abort codes (CiA 301).
t.check(abort_of(upload(0x2345, 0)) == 0x06020000, "no such object → 0x06020000")
t.check(abort_of(upload(0x1018, 9)) == 0x06090011, "no such sub-index → 0x06090011")
t.check(abort_of(download(0x6041, 0, b"\x27\x00")) == 0x06010002, "read-only → 0x06010002")
t.check(abort_of(download(0x1017, 0, b"\x64\0\0\0")) == 0x06070010, "wrong length → 0x06070010")
t.check(abort_of(sdo(b"\xE0")) == 0x05040001, "unknown command specifier → 0x05040001")
sdo(struct.pack("<BHBI", 0x21, 0x2000, 0, 14))
sdo(bytes([0x00]) + b"abcdefg")
t.check(abort_of(sdo(bytes([0x00]) + b"hijklmn")) == 0x05030000,
        "a segment whose toggle bit did not alternate → 0x05030000")
t.check(abort_of(download(0x2000, 0, b"x" * 40)) == 0x06070012, "40 bytes for 32 → 0x06070012")

# Heartbeat producer: 50 ms, pre-operational (0x7F); NMT start → operational (0x05).
t.check(download(0x1017, 0, b"\x32\x00") is None, "0x1017 = 50 ms")
start = time.monotonic()
n = len(received)
recv_until(lambda m: False, 1.0)
beats = [m for _, m in received[n:] if m.arbitration_id == 0x700 + NODE]
t.check(17 <= len(beats) <= 23, f"{len(beats)} heartbeats in 1 s (50 ms)")
t.check(all(bytes(m.data) == b"\x7f" for m in beats), "pre-operational")
send(0x000, [0x01, NODE])
# A heartbeat already on the link when the NMT command went out still says pre-operational:
# allow up to two (100 ms of a loaded machine), then the next must say operational.
n = len(received)
hb = recv_until(lambda m: m.arbitration_id == 0x700 + NODE and bytes(m.data) != b"\x7f", 0.5)
stale = [m for _, m in received[n:] if m.arbitration_id == 0x700 + NODE and bytes(m.data) == b"\x7f"]
t.check(hb is not None and bytes(hb.data) == b"\x05" and len(stale) <= 2,
        f"NMT start → operational ({len(stale)} pre-operational heartbeats in flight before it)")


def enable():
    for cw in (0x06, 0x07, 0x0F):
        r = download(0x6040, 0, struct.pack("<H", cw))
        if r is not None:
            t.fail(f"0x6040 = {cw:#x}: {r}")
    return time.monotonic()


def statusword():
    return struct.unpack("<H", upload(0x6041, 0))[0]


def emcy_after(k, code):
    for when, m in received[k:]:
        if m.arbitration_id == 0x080 + NODE and struct.unpack_from("<H", bytes(m.data))[0] == code:
            return when, bytes(m.data)
    return None, None


# Enabled over SDO writes (no RPDO at all): the RPDO watchdog counts from entering operation
# enabled, not from an RPDO long ago (the bug: it fired within 1 ms).
k = len(received)
enabled = enable()
t.check(statusword() & 0x6F == 0x27, "operation enabled, and still so when read back")
recv_until(lambda m: m.arbitration_id == 0x080 + NODE, WATCHDOG_S + 0.5)
when, data = emcy_after(k, 0x8250)
t.check(when is not None, "EMCY 0x8250 (RPDO timeout) once the watchdog expired")
t.check(WATCHDOG_S - 0.05 <= when - enabled <= WATCHDOG_S + 0.25,
        f"{when - enabled:.3f} s after enabling (watchdog {WATCHDOG_S} s)")
t.check(data[2] == 0x11, f"EMCY error register 0x11 (communication, generic): {data.hex()}")
t.check(upload(0x1001, 0) == b"\x11", "0x1001 reads what the EMCY said")
t.check(statusword() & 0x6F == 0x07, "quick stop active (0x6007 = 3, the default)")

# Recovery: disable voltage, then up again; the error is cleared and said so (EMCY 0x0000).
k = len(received)
t.check(download(0x6040, 0, b"\x00\x00") is None, "disable voltage")
enable()
recv_until(lambda m: m.arbitration_id == 0x080 + NODE, 0.3)
t.check(emcy_after(k, 0x0000)[0] is not None, "EMCY 0x0000 (error reset)")
t.check(upload(0x1001, 0) == b"\x00", "0x1001 cleared")

# Heartbeat consumer: watch node 0x7F's heartbeat. While it comes the drive stays
# enabled; when it stops, EMCY 0x8130 and the 0x6007 reaction (before the RPDO watchdog).
t.check(download(0x6040, 0, b"\x00\x00") is None, "disable voltage")
CONSUMER_MS = 250  # python's 20 ms beats may stall on a busy machine: a wide margin
t.check(download(0x1016, 1, struct.pack("<I", 0x7F << 16 | CONSUMER_MS)) is None,
        f"0x1016:01 = node 0x7F, {CONSUMER_MS} ms")
t.check(u32(upload(0x1016, 1)) == 0x7F << 16 | CONSUMER_MS, "read back")
send(0x77F, [0x05])
k = len(received)
enabled = enable()
last_beat = time.monotonic()
while time.monotonic() < enabled + 0.25:
    send(0x77F, [0x05])
    last_beat = time.monotonic()
    recv_until(lambda m: False, 0.02)
t.check(emcy_after(k, 0x8130)[0] is None, "no heartbeat error while the host's heartbeat comes")
recv_until(lambda m: m.arbitration_id == 0x080 + NODE and m.data[0] == 0x30, 0.5)
when, data = emcy_after(k, 0x8130)
t.check(when is not None, "EMCY 0x8130 (heartbeat lost) when it stops")
t.check(CONSUMER_MS / 1000 - 0.02 <= when - last_beat <= CONSUMER_MS / 1000 + 0.25,
        f"{when - last_beat:.3f} s after the last heartbeat ({CONSUMER_MS} ms)")
t.check(statusword() & 0x6F == 0x07, "quick stop active")
bus.shutdown()

code = t.stop(sim)
text = t.read(out)
print(text)
t.check(code == 0, "nav-sim exits 0")
t.check("slcan0: bus health: " in text and ", 0 malformed" in text, "nav-sim's bus health line")
print("PASS")
