"""The protocol against the real daemon on sim: and replay: devices."""
import json
import os
import socket
import time
import unittest

from imud_harness import Client, DaemonTest

SIM = "sim:?rate=500&seed=3"


class ProtocolTest(DaemonTest):
    def test_version_devices_watch_poll_on_sim(self):
        d = self.daemon(devices=[SIM])
        c = Client(d.socket)
        self.assertEqual(c.version["proto_major"], 1)
        devs = c.request("?DEVICES;", "DEVICES")["devices"]
        self.assertEqual(len(devs), 1)
        self.assertEqual(devs[0]["driver"], "sim")
        self.assertEqual(devs[0]["state"], "running")
        name = devs[0]["path"]
        w = c.request('?WATCH={"enable":true,"raw":true,"corrected":true,"attitude":true,"bias":true};', "WATCH")
        self.assertTrue(w["enable"])
        seen = {}
        end = time.monotonic() + 5
        while time.monotonic() < end and len(seen) < 4:
            o = c.read()
            if o and o["class"] in ("IMU", "ATT", "BIAS"):
                seen[(o["class"], o.get("kind"))] = o
        self.assertIn(("IMU", "raw"), seen)
        self.assertIn(("IMU", "corrected"), seen)
        self.assertIn(("ATT", None), seen)
        self.assertIn(("BIAS", None), seen)
        raw = seen[("IMU", "raw")]
        # Gravity in m/s² and a gyro in deg/s: the units of the edge.
        g = (raw["acc_x"] ** 2 + raw["acc_y"] ** 2 + raw["acc_z"] ** 2) ** 0.5
        self.assertAlmostEqual(g, 9.81, delta=1.5)
        self.assertEqual(raw["device"], name)
        poll = c.request("?POLL;", "POLL")
        self.assertEqual(poll["active"], 1)
        self.assertEqual(len(poll["att"]), 1)
        self.assertIn("heading_ref", poll["att"][0])
        self.assertEqual("heading" in poll["att"][0], poll["att"][0]["heading_ref"] != "none")

    def test_set_of_several_controls_is_all_or_none(self):
        d = self.daemon(devices=[SIM])
        c = Client(d.socket)
        name = c.request("?DEVICES;", "DEVICES")["devices"][0]["path"]

        def values():
            g = c.request('?GET={"device":%s};' % json.dumps(name), "CONTROLS")
            return {x["name"]: x.get("value") for x in g["controls"]}

        before = values()
        self.assertNotEqual(before["method"], "paper")
        # A bad device control after a good estimator one; a bad estimator one after a good
        # device one: both refused whole.
        for bad in ({"method": "paper", "profile": "no-such-profile"},
                    {"profile": "turns", "rate_hz": -5},
                    {"method": "static", "gyr_range": "fast"}):
            line = "?SET=%s;" % json.dumps({"device": name, "controls": bad})
            reply = c.request(line, "CONTROLS")
            self.assertEqual(reply["class"], "ERROR", (bad, reply))
            after = values()
            for k in bad:
                self.assertEqual(after[k], before[k], "%s changed by a refused ?SET %s" % (k, bad))
        ok = c.request('?SET=%s;' % json.dumps({"device": name, "controls": {"method": "paper", "profile": "turns"}}),
                       "CONTROLS")
        self.assertEqual(ok["class"], "CONTROLS", ok)
        after = values()
        self.assertEqual((after["method"], after["profile"]), ("paper", "turns"))

    def test_watch_rate_decimates(self):
        d = self.daemon(devices=[SIM])
        c = Client(d.socket)
        c.request('?WATCH={"enable":true,"raw":true,"corrected":false,"rate":10};', "WATCH")
        c.until("IMU")
        t0 = time.monotonic()
        n = 0
        while time.monotonic() - t0 < 2.0:
            o = c.read(0.5)
            if o and o["class"] == "IMU":
                n += 1
        # 500 Hz decimated to 10 Hz: about 20 in 2 s, far from 1000.
        self.assertGreater(n, 5)
        self.assertLess(n, 60)

    def test_replay_device_streams_the_file(self):
        log = os.path.join(self.tmp, "small.csv")
        with open(log, "w") as f:
            f.write("t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,mag_x_uT,mag_y_uT,mag_z_uT\n")
            for i in range(400):
                f.write("%.3f,0.01,0.02,0.03,0,0,9.81,20,0,-40\n" % (i * 0.005))
        d = self.daemon()
        c = Client(d.socket)
        c.request('?WATCH={"enable":true,"raw":true,"corrected":false};', "WATCH")
        add = c.request('?ADD={"uri":"replay:%s?speed=max"};' % log, "DEVICE")
        self.assertEqual(add.get("event"), "add")
        seqs = []
        end = time.monotonic() + 10
        while time.monotonic() < end and len(seqs) < 400:
            o = c.read(1.0)
            if o and o["class"] == "IMU":
                seqs.append(o["seq"])
                self.assertAlmostEqual(o["gyro_z"], 0.03 * 180 / 3.141592653589793, places=3)
        self.assertEqual(seqs, list(range(400)))

    def test_garbage_oversized_and_unknown_requests_keep_the_connection(self):
        d = self.daemon(devices=[SIM])
        c = Client(d.socket)
        for bad in ["hello", "?NOSUCH;", "?WATCH={not json};", "?SET=[1,2];", '?GET={"device":"nope"};',
                    "?" + "A" * 5000 + ";", "\x00\xff\xfe", '?WATCH={"rate":"fast"};']:
            o = c.request(bad, "ERROR")
            self.assertEqual(o["class"], "ERROR", bad)
            self.assertTrue(o["message"])
        # Still usable afterwards.
        self.assertEqual(c.request("?DEVICES;", "DEVICES")["class"], "DEVICES")

    def test_flooding_client_is_disconnected_and_daemon_keeps_serving(self):
        d = self.daemon(devices=[SIM])
        c = Client(d.socket)
        try:
            with self.assertRaises((EOFError, ConnectionResetError, BrokenPipeError)):
                for _ in range(200):
                    c.sock.sendall(b"garbage garbage\n")
                for _ in range(1000):
                    c.read(2.0)
        finally:
            c.close()
        other = Client(d.socket)
        self.assertEqual(other.request("?DEVICES;", "DEVICES")["class"], "DEVICES")

    def test_fifty_clients_at_once(self):
        d = self.daemon(devices=[SIM])
        clients = [Client(d.socket) for _ in range(50)]
        for c in clients:
            c.send('?WATCH={"enable":true,"bias":true};')
        for c in clients:
            c.until("WATCH")
        for c in clients:
            o = c.until("BIAS", timeout=5)
            self.assertIn("gyro_z", o)
        for c in clients:
            c.close()
        self.assertEqual(Client(d.socket).request("?DEVICES;", "DEVICES")["devices"][0]["state"], "running")

    def test_client_that_never_reads_gets_overflow_and_others_lose_nothing(self):
        d = self.daemon(devices=["sim:?rate=2000&seed=5"])
        slow = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        slow.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
        slow.connect(d.socket)
        slow.sendall(b'?WATCH={"enable":true,"raw":true,"corrected":true,"attitude":true,"bias":true};\n')
        good = Client(d.socket)
        good.request('?WATCH={"enable":true,"raw":true,"corrected":false};', "WATCH")
        last = None
        gaps = 0
        end = time.monotonic() + 4
        while time.monotonic() < end:
            o = good.read(1.0)
            if o and o["class"] == "IMU":
                if last is not None and o["seq"] != last + 1:
                    gaps += 1
                last = o["seq"]
            self.assertNotEqual(o and o["class"], "OVERFLOW")
        self.assertEqual(gaps, 0, "a client that keeps reading lost samples")
        # Now the slow one reads: it must be told how much it lost.
        slow.settimeout(5)
        buf = b""
        found = None
        end = time.monotonic() + 10
        while time.monotonic() < end and found is None:
            buf += slow.recv(1 << 20)
            for line in buf.split(b"\n")[:-1]:
                o = json.loads(line)
                if o["class"] == "OVERFLOW":
                    found = o
            buf = buf[buf.rfind(b"\n") + 1:]
        self.assertIsNotNone(found, "no OVERFLOW for a client that did not read")
        self.assertGreater(found["lost"], 0)
        slow.close()


if __name__ == "__main__":
    unittest.main()
