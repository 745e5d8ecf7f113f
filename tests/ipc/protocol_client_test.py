#!/usr/bin/python3
"""Speaks the imud protocol with nothing but the Python standard library, against
ipc_test_server: greeting, errors, WATCH with rate, the stream classes and their fields."""
import json
import os
import socket
import subprocess
import sys
import tempfile
import time


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


class Conn:
    def __init__(self, path):
        self.sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        self.sock.settimeout(5)
        self.sock.connect(path)
        self.buf = b""

    def send(self, line):
        self.sock.sendall(line.encode() + b"\n")

    def read(self):
        while b"\n" not in self.buf:
            chunk = self.sock.recv(65536)
            if not chunk:
                fail("server closed the connection")
            self.buf += chunk
        line, self.buf = self.buf.split(b"\n", 1)
        obj = json.loads(line)  # every line must be one JSON object
        if not isinstance(obj, dict) or "class" not in obj:
            fail("not an object with a class: %r" % line)
        return obj

    def read_class(self, cls, limit=2000):
        for _ in range(limit):
            obj = self.read()
            if obj["class"] == cls:
                return obj
        fail("no %s" % cls)


def main():
    server_bin = sys.argv[1]
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "imud.sock")
        proc = subprocess.Popen([server_bin, path], stdin=subprocess.PIPE, stdout=subprocess.PIPE)
        try:
            if proc.stdout.readline().strip() != b"ready":
                fail("server did not start")
            run(path)
        finally:
            proc.stdin.close()
            if proc.wait(timeout=10) != 0:
                fail("server exit status %d" % proc.returncode)
    print("OK")


def run(path):
    c = Conn(path)
    v = c.read()
    if v["class"] != "VERSION" or v["proto_major"] != 1 or "release" not in v:
        fail("bad greeting %r" % v)

    c.send("?NOSUCH;")
    e = c.read()
    if e["class"] != "ERROR" or "NOSUCH" not in e["message"]:
        fail("bad error %r" % e)
    c.send("?VERSION")  # no ';': still a request
    if c.read()["class"] != "VERSION":
        fail("no VERSION reply")

    c.send('?WATCH={"enable":true,"raw":true,"bias":true,"rate":50};')
    w = c.read()
    if w["class"] != "WATCH" or not w["enable"] or w["rate"] != 50 or not w["attitude"]:
        fail("bad WATCH reply %r" % w)
    d = c.read()
    if d["class"] != "DEVICES" or d["devices"][0]["path"] != "sim0":
        fail("bad DEVICES %r" % d)

    seen = {}
    start = time.monotonic()
    while len(seen) < 4 or min(len(v) for v in seen.values()) < 5:
        if time.monotonic() - start > 10:
            fail("streams incomplete: %r" % {k: len(v) for k, v in seen.items()})
        o = c.read()
        key = o["class"] + ("/" + o["kind"] if o["class"] == "IMU" else "")
        seen.setdefault(key, []).append(o)
    for o in seen["IMU/raw"] + seen["IMU/corrected"]:
        for f in ("device", "seq", "t_ns", "acc_x", "acc_y", "acc_z", "gyro_x", "gyro_y", "gyro_z"):
            if f not in o:
                fail("IMU without %s: %r" % (f, o))
        if not isinstance(o["t_ns"], int) or not isinstance(o["seq"], int):
            fail("t_ns and seq must be integers: %r" % o)
        if o["seq"] % 4 != 0:
            fail("rate 50 of a 200 Hz device keeps every 4th sample, got seq %d" % o["seq"])
        if abs(o["acc_z"] - 9.80665) > 1e-5:
            fail("acc_z %r" % o["acc_z"])
    raw = seen["IMU/raw"][0]
    if abs(raw["gyro_x"] - 0.01 * 180 / 3.141592653589793) > 1e-4:
        fail("gyro not in deg/s: %r" % raw["gyro_x"])
    for o in seen["ATT"]:
        if o["heading_ref"] not in ("none", "gyro", "magnetic", "true"):
            fail("bad heading_ref %r" % o)
        if "heading" in o and (not 0 <= o["heading"] < 360 or o["yaw"] != o["heading"]):
            fail("bad heading %r" % o)
        if o["heading_ref"] != "none" and "heading" not in o:
            fail("a %s heading missing in %r" % (o["heading_ref"], o))
        q = o["quat"]
        if abs(q["w"] ** 2 + q["x"] ** 2 + q["y"] ** 2 + q["z"] ** 2 - 1) > 1e-5:
            fail("quaternion not unit %r" % q)
        if not isinstance(o["stationary"], bool) or not isinstance(o["mag_disturbed"], bool):
            fail("flags must be booleans %r" % o)
    for o in seen["BIAS"]:
        if o["method"] != "demo" or "sigma" not in o or "gyro_z" not in o:
            fail("bad BIAS %r" % o)

    c.send('?WATCH={"enable":false}')
    c.read_class("WATCH")
    c.send("?SET={};")
    s = c.read_class("SET")
    if s.get("ok") is not True:
        fail("root SET refused %r" % s)


if __name__ == "__main__":
    main()
