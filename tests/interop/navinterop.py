"""Shared helpers of the python-can interop tests (tests/interop/*.py, run by ctest).

Each test uses python-can (Debian's python3-can) as the other end of a tablenav tool. Where
python-can is missing the test exits 77, which ctest reports as skipped (SKIP_RETURN_CODE),
with the reason on stderr. Every wait is bounded; the tools started are killed at exit.
"""

import argparse
import atexit
import fcntl
import os
import re
import select
import signal
import struct
import subprocess
import sys
import termios
import time

SKIP = 77


def need_can():
    try:
        import can  # noqa: F401
        import serial  # noqa: F401
    except ImportError as e:
        print(f"SKIP: python3-can (and python3-serial) are needed for this test: {e}; "
              "install them with scripts/setup.sh", file=sys.stderr)
        sys.exit(SKIP)
    import can
    return can


def parse_args():
    p = argparse.ArgumentParser()
    p.add_argument("--nav-run", required=True)
    p.add_argument("--nav-sim", required=True)
    p.add_argument("--nav-map", required=True)
    p.add_argument("--work", required=True)
    a = p.parse_args()
    os.makedirs(a.work, exist_ok=True)
    return a


_children = []


def _kill_children():
    for p in _children:
        if p.poll() is None:
            p.kill()
            p.wait()


atexit.register(_kill_children)


def start(args, output_path):
    """Starts a tool with stdout and stderr in output_path."""
    out = open(output_path, "w")
    p = subprocess.Popen(args, stdout=out, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
    _children.append(p)
    return p


def wait_for_text(path, pattern, timeout_s, process=None):
    """Waits until the file matches `pattern` (a regex); returns the match."""
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        try:
            with open(path) as f:
                m = re.search(pattern, f.read())
            if m:
                return m
        except FileNotFoundError:
            pass
        if process is not None and process.poll() is not None:
            break
        time.sleep(0.02)
    fail(f"'{pattern}' did not appear in {path} within {timeout_s} s:\n" + read(path))


def read(path):
    try:
        with open(path) as f:
            return f.read()
    except FileNotFoundError:
        return "(no file)"


def stop(p, timeout_s=10):
    """SIGTERM, then the exit code (killed after the timeout)."""
    if p.poll() is None:
        p.send_signal(signal.SIGTERM)
    try:
        return p.wait(timeout_s)
    except subprocess.TimeoutExpired:
        p.kill()
        return p.wait()


def fail(message):
    print("FAIL: " + message, file=sys.stderr)
    sys.exit(1)


def check(condition, message):
    if not condition:
        fail(message)
    print("ok: " + message)


def build_bundle(args, out_dir):
    subprocess.run([args.nav_map, "build", "maps/eurobot.yaml", "-o", out_dir], check=True,
                   stdout=subprocess.DEVNULL, timeout=300)
    return out_dir


class PtyPort:
    """The master end of a pty with the part of pyserial's interface python-can's slcan bus
    uses, so python-can can sit on the adapter side of a pty whose slave nav-run opens (a
    master has no path pyserial could open)."""

    def __init__(self, fd):
        self.fd = fd
        self.timeout = None
        self.write_timeout = None
        os.set_blocking(fd, False)

    @property
    def in_waiting(self):
        buf = fcntl.ioctl(self.fd, termios.FIONREAD, b"\0\0\0\0")
        return struct.unpack("i", buf)[0]

    def read(self, size=1):
        r, _, _ = select.select([self.fd], [], [], self.timeout)
        if not r:
            return b""
        try:
            return os.read(self.fd, size)
        except BlockingIOError:
            return b""

    def write(self, data):
        view = memoryview(data)
        end = time.monotonic() + 1.0
        while view and time.monotonic() < end:
            try:
                n = os.write(self.fd, view)
                view = view[n:]
            except BlockingIOError:
                select.select([], [self.fd], [], 0.01)
        return len(data)

    def flush(self):
        pass

    def close(self):
        pass

    def fileno(self):
        return self.fd


def open_pty_pair():
    """A pty in raw mode: (master fd, slave path). The slave stays open here too, so the
    master never sees a hang-up while nav-run reopens it."""
    master, slave = os.openpty()
    attrs = termios.tcgetattr(slave)
    # cfmakeraw
    attrs[0] &= ~(termios.IGNBRK | termios.BRKINT | termios.PARMRK | termios.ISTRIP |
                  termios.INLCR | termios.IGNCR | termios.ICRNL | termios.IXON)
    attrs[1] &= ~termios.OPOST
    attrs[3] &= ~(termios.ECHO | termios.ECHONL | termios.ICANON | termios.ISIG | termios.IEXTEN)
    attrs[2] &= ~(termios.CSIZE | termios.PARENB)
    attrs[2] |= termios.CS8
    termios.tcsetattr(slave, termios.TCSANOW, attrs)
    return master, os.ttyname(slave), slave
