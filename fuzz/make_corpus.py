#!/usr/bin/env python3
"""Regenerates the seed corpora in fuzz/corpus/ from the repository's own inputs.

Usage: python3 fuzz/make_corpus.py NAV_MAP NAV_RUN   (the Release nav-map and nav-run binaries)
Files are small on purpose: libFuzzer's default -max_len is the largest seed.
"""
import os, shutil, struct, subprocess, sys, tempfile

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
corpus = os.path.join(root, "fuzz", "corpus")
nav_map, nav_run = sys.argv[1], sys.argv[2]


def put(harness, name, data):
    d = os.path.join(corpus, harness)
    os.makedirs(d, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def read(path):
    with open(os.path.join(root, path), "rb") as f:
        return f.read()


def files_in(d):
    return sorted(os.path.join(d, f) for f in os.listdir(os.path.join(root, d)))


# Maps: the bundled ones, the scenario map, the bad-map fixtures, the tiny seed map.
for p in files_in("maps") + files_in("tests/scenarios/maps") + files_in("tests/fixtures/bad"):
    put("map_yaml", os.path.basename(os.path.dirname(p)) + "-" + os.path.basename(p), read(p))
put("map_yaml", "tiny-map.yaml", read("fuzz/corpus/tiny-map.yaml"))

# Drive configurations: the shipped ones and a mapped one.
for p in files_in("config"):
    if os.path.basename(p).startswith("drives-"):
        put("drive_config", os.path.basename(p), read(p))

# Sensors files (tablenav-sensors/1): the shipped ones.
for p in files_in("config"):
    if os.path.basename(p).startswith("sensors-"):
        put("sensors_yaml", os.path.basename(p), read(p))
put("drive_config", "mapped.yaml", """format: tablenav-drives/1
protocol: mapped
left: {sign: -1}
mapped:
  left:
    setpoint: {id: 0x300, dlc: 4, offset_bits: 0, bits: 16, type: signed, scale: 0.5}
    velocity: {id: 0x310, offset_bits: 0, bits: 16, type: signed, scale: 0.5, period_s: 0.01}
    position: {id: 0x310, offset_bits: 16, bits: 32, type: signed, endian: big, scale: 0.1}
    fault: {id: 0x310, offset_bits: 48, bits: 8, type: unsigned}
  right:
    setpoint: {id: 0x300, dlc: 4, offset_bits: 16, bits: 16, type: signed, scale: 0.5}
    velocity: {id: 0x311, offset_bits: 0, bits: 32, type: float32, period_s: 0.02,
               stale_after_s: 0.05}
    heartbeat: {id: 0x18FF0001, period_s: 0.1}
""")

# Run inputs: selector byte 0 params, 1 mission (eurobot goals), 2 opponent, 3 --goal.
for p in files_in("tests/scenarios/params"):
    put("run_inputs", "params-" + os.path.basename(p), b"\x00" + read(p))
for p in files_in("tests/scenarios/missions"):
    put("run_inputs", "mission-" + os.path.basename(p), b"\x01" + read(p))
put("run_inputs", "mission-tiny",
    b"\x01mission:\n  - {goal: target}\n  - {goal: [300, 700], ranking: gdwa-rhc}\n"
    b"  - {goal: start, no_reverse: true}\n")
put("run_inputs", "opponent-crossing", b"\x02" + read("tests/scenarios/opponent-crossing.yaml"))
for i, g in enumerate(["target", "100,200", "1500,1000,90"]):
    put("run_inputs", "goal-%d" % i, b"\x03" + g.encode())

def with_symmetry(container):
    """The "=== NAME" container with {"axis": "x", "at_mm": 500} added to its map.json."""
    import json
    out = []
    for part in container.split(b"=== ")[1:]:
        name, _, body = part.partition(b"\n")
        if name == b"map.json":
            m = json.loads(body)
            m["symmetry"] = {"axis": "x", "at_mm": 500.0, "one_sided": []}
            body = json.dumps(m, sort_keys=True, separators=(",", ":")).encode() + b"\n"
        out.append(b"=== " + name + b"\n" + body)
    return b"".join(out)


# A bundle of the tiny map, as the bundle harness's "=== NAME" container, and its grids.
tmp = tempfile.mkdtemp()
try:
    b = os.path.join(tmp, "tiny")
    subprocess.run([nav_map, "build", os.path.join(root, "fuzz/corpus/tiny-map.yaml"), "-o", b,
                    "--resolution-mm", "100", "--max-overshoot-mm", "40"], check=True,
                   stdout=subprocess.DEVNULL)
    parts = []
    for name in sorted(os.listdir(b), key=lambda n: (n != "manifest.json", n)):
        with open(os.path.join(b, name), "rb") as f:
            parts.append(b"=== " + name.encode() + b"\n" + f.read())
        if name.endswith(".npy"):
            with open(os.path.join(b, name), "rb") as f:
                put("npy", name, struct.pack("<HH", 10, 8) + f.read())
    put("bundle", "tiny", b"".join(parts))
    # The same without the planning artefacts (a bundle of build_bundle alone).
    put("bundle", "tiny-no-planning", b"".join(p for p in parts if not p.startswith(b"=== nf")
                                                and not p.startswith(b"=== graph")))
    # And with a symmetry in its map.json (the tiny block mirrors across x = 500); the harness
    # fixes the manifest's digests.
    put("bundle", "tiny-symmetry", with_symmetry(b"".join(parts)))
    # A trajectory log of a short run on it.
    log = os.path.join(tmp, "run.csv")
    subprocess.run([nav_run, b, "--start", "150,150,0", "--goal", "target", "--log", log],
                   check=True, stdout=subprocess.DEVNULL)
    with open(log, "rb") as f:
        lines = f.read().split(b"\n")
    put("trajectory_csv", "tiny-run.csv", b"\n".join(lines[:25]) + b"\n")
finally:
    shutil.rmtree(tmp)
put("trajectory_csv", "minimal.csv",
    "t_s,x_mm,y_mm,theta_rad,v_left_mm_s,v_right_mm_s\n0,1,2,0.5,3,4\n0.05,1.5,2,0.5,3,4\n")
put("trajectory_csv", "opponent.csv",
    "t_s,x_mm,y_mm,theta_rad,v_left_mm_s,v_right_mm_s,shape,opp_x_mm,opp_y_mm\n"
    "0,1,2,0.5,3,4,default,100,200\n0.05,1.5,2,0.5,3,4,arm_open,nan,nan\n")

# CAN frames. ODrive CAN Simple: id = node << 5 | command; CiA 402: TPDO1/2, heartbeat, SDO.
def odrive(node, cmd, data):
    return (node << 5 | cmd, data)

odrive_frames = [
    odrive(0, 0x01, struct.pack("<IBBBB", 0, 8, 0, 1, 0)),       # heartbeat: closed loop
    odrive(1, 0x01, struct.pack("<IBBBB", 0, 1, 0, 1, 0)),       # heartbeat: idle
    odrive(0, 0x09, struct.pack("<ff", 1.25, -0.5)),             # encoder estimates
    odrive(1, 0x09, struct.pack("<ff", -3.0, 2.0)),
    odrive(0, 0x01, struct.pack("<IBBBB", 0x800, 8, 0, 1, 0)),   # heartbeat with an axis error
]
cia_frames = [
    (0x701, b"\x05"), (0x702, b"\x7f"),                           # heartbeats
    (0x181, struct.pack("<Hi", 0x0637, 1000)),                    # TPDO1 statusword + velocity
    (0x281, struct.pack("<i", 123456)),                           # TPDO2 position
    (0x581, b"\x60\x00\x18\x01\x00\x00\x00\x00"),                 # SDO download ok
    (0x582, b"\x80\x00\x18\x01\x00\x00\x02\x06"),                 # SDO abort
    (0x081, b"\x10\x32\x01\x00\x00\x00\x00\x00"),                 # EMCY
]
mapped_frames = [(0x310, struct.pack("<hiB", -200, 1234, 0) + b"\x00"),
                 (0x311, struct.pack("<f", 150.0) + b"\x00" * 4)]


def record(id_, data, action=0, dt=10, extended=False):
    word = id_ | (0x80000000 if extended else 0)
    return struct.pack("<IB", word, len(data)) + data.ljust(8, b"\x00") + bytes([action, dt])


for proto, frames in [(0, odrive_frames), (1, cia_frames), (2, mapped_frames)]:
    body = b"".join(record(i, d, action=(k % 4) << 5) for k, (i, d) in enumerate(frames))
    put("drive_frames", "proto-%d" % proto, bytes([proto]) + body)
put("drive_frames", "mapped-heartbeat",
    b"\x02" + record(0x18FF0001, b"\x01", extended=True) + record(0x311, b"\x00\x00\xc0\x7f"))

# candump -L: ODrive traffic as nav-run --can-log records it.
lines = []
t = 1700000000.0
for k in range(12):
    i, d = odrive_frames[k % len(odrive_frames)]
    lines.append("(%.6f) can0 %03X#%s" % (t + 0.01 * k, i, d.hex().upper()))
lines.append("(%.6f) can0 12345678#R" % (t + 0.2))
lines.append("(%.6f) vcan1 7FF#R8" % (t + 0.3))
lines.append("(%.6f) slcan0 1FFFFFFF#11.22.33" % (t + 0.4))
put("candump", "odrive-heartbeats.log", "\n".join(lines) + "\n")

# SLCAN replies: frames (with and without timestamps), acks, status, version, errors.
put("slcan", "frames", b"t1238112233445566778899\rT1234567821122\rr1230\rR123456788\r"
                       b"t0010\rt7FF81122334455667788ABCD\r")
put("slcan", "replies", b"\r\a\rz\rZ\rF00\rF84\rV1013\rN1234\r\r\n")

# cannelloni v2 datagrams: data, RTR, extended, error frame.
def cannelloni(seq, frames):
    out = struct.pack(">BBBH", 2, 0, seq, len(frames))
    for can_id, data in frames:
        out += struct.pack(">IB", can_id, len(data)) + (b"" if can_id & 0x40000000 else data)
    return out

put("cannelloni", "data", b"\x08" + cannelloni(1, [(0x123, b"\x11\x22"), (0x80012345, b"\x01"),
                                                  (0x40000456, b"\x00" * 4)]))
put("cannelloni", "error-frame", b"\x08" + cannelloni(7, [(0x20000040, b"\x00" * 8)]))

# UDP sensor messages (one JSON object per datagram).
put("sensor_json", "pose", '{"type":"pose","t":12.5,"x":1500,"y":1000.25,"theta":-0.5,'
                           '"sigma_xy":5,"sigma_theta":0.01}')
put("sensor_json", "pose-age", '{"type":"pose","age":0.05,"x":4,"y":-3,"sigma_xy":2e1}')
put("sensor_json", "robots", '{"type":"robots","t":3,"robots":[{"id":1,"x":2200,"y":900,'
                             '"radius":160,"vx":300,"vy":-20},{"x":500,"y":500,"radius":150}]}')
put("sensor_json", "robots-empty", '{"type":"robots","age":0,"robots":[]}')
put("sensor_json", "bad-escape", '{"type":"po\\u0073e","t":1}')

# Sensor CAN frames for fuzz_sensor_can's fixed configuration: 14-byte records.
def sensor_record(id_, data, dt=10, extended=False, rtr=False):
    word = id_ | (0x80000000 if extended else 0) | (0x40000000 if rtr else 0)
    return struct.pack("<IB", word, len(data)) + data.ljust(8, b"\x00") + bytes([dt])

put("sensor_can", "pose-and-robots",
    sensor_record(0x310, struct.pack("<hhhBB", 12345, -3000, 5000, 20, 50)) +
    sensor_record(0x320, struct.pack("<hhIBB", 2000, 900, 0x00F0_0096, 1, 0)) +
    sensor_record(0x18FF0321, struct.pack("<h", 1500) + struct.pack(">f", 800.0) + b"\x02",
                  extended=True) +
    sensor_record(0x320, b"\x00" * 8) + sensor_record(0x310, b"\x01\x02", rtr=True))

# Command lines (one argument a line; byte 0 is the tool) over fuzz_cli's fixture files.
cli = {
    "map-check": (0, ["check", "map.yaml"]),
    "map-check-bad": (0, ["check", "bad.yaml"]),
    "map-decompose": (0, ["decompose", "map.yaml", "--json", "--decomposition", "cgal-optimal"]),
    "map-path": (0, ["path", "b", "--from", "150,150", "--to", "850,650", "--json"]),
    "map-export-ros": (0, ["export-ros", "b", "--goal", "target", "-o", "ros"]),
    "map-build": (0, ["build", "map.yaml", "-o", "out", "--resolution-mm", "200",
                      "--corridor-mm", "300"]),
    "map-help": (0, ["--help"]),
    "run-goal": (1, ["b", "--start", "150,150,0", "--goal", "target", "--log", "run.csv",
                     "--ranking", "gdwa-rhc", "--params", "params.yaml"]),
    "run-mission": (1, ["b", "--start", "150,150,0", "--mission", "mission.yaml",
                        "--opponent", "opponent.yaml", "--sampling", "stochastic-grid",
                        "--seed", "3"]),
    "run-log-bus": (1, ["b", "--start", "150,150,0", "--goal", "850,650,90", "--bus",
                        "log:can.log", "--drives", "drives.yaml", "--can-log", "rec.log"]),
    "run-slcan": (1, ["b", "--start", "150,150,0", "--goal", "start", "--bus",
                      "slcan:tty@115200,bitrate=500000", "--drives", "cia402.yaml"]),
    "render-map": (2, ["b", "-o", "a.svg", "--layers", "all", "--robot-at", "150,150,45"]),
    "render-traj": (2, ["b", "-o", "a.png", "--trajectory", "traj.csv", "--every", "5",
                        "--px-per-mm", "0.05"]),
    "render-collision": (2, ["b", "-o", "c.svg", "--view-kind", "collision", "--pose",
                             "150,150,0", "--wheels", "200,300"]),
    "render-samples": (2, ["b", "-o", "s.svg", "--view-kind", "samples", "--pose",
                           "150,150,0", "--wheels", "200,300", "--goal", "target",
                           "--ranking", "gdwa-rhc", "--resolution", "5"]),
    "sim-pty": (3, ["map.yaml", "--bus", "slcan:pty", "--start", "start", "--log", "sim.csv",
                    "--pty-link", "ttylink"]),
    "sim-bundle": (3, ["b", "--bus", "slcan:pty", "--start", "150,150,0", "--drives",
                       "cia402.yaml", "--drop-rate", "0.1"]),
}
for name, (tool, args) in cli.items():
    put("cli", name, bytes([tool]) + "\n".join(args).encode())
