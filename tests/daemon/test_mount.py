"""Mount rotations against the real daemon: a 90° turn about z turns the heading by 90°, a
non-rotation is refused at start, on ?ADD and on reload, and lin_acc comes only on request."""
import math
import os
import signal
import unittest

from imud_harness import Client, DaemonTest, wait_until

SIM = "sim:?rate=100&seed=11&profile=still"
NOT_A_ROTATION = "1,0,0,0,1,0,0,0,-1"  # a reflection: det -1


def wrapped(deg):
    """An angle difference in (-180, 180]."""
    d = math.fmod(deg, 360.0)
    if d > 180:
        d -= 360
    elif d <= -180:
        d += 360
    return d


class MountTest(DaemonTest):
    def client(self, d):
        c = Client(d.socket)
        self.addCleanup(c.close)
        return c

    def config(self, turned_mount):
        # The same sim twice; the URIs differ (one device per URI), the trajectory does not.
        return ('[[device]]\nuri = "%s&mount=identity"\nname = "plain"\n'
                '[[device]]\nuri = "%s"\nname = "turned"\nmount = "%s"\n' % (SIM, SIM, turned_mount))

    def test_rot_z_90_turns_the_heading_by_90_degrees(self):
        d = self.daemon(config=self.config("rot-z-90"))
        c = self.client(d)
        c.request('?WATCH={"enable":true,"corrected":false,"attitude":true};', "WATCH")
        heading = {}  # seq -> {device: heading}
        settled = []

        def turned_by_90():
            o = c.read(1.0)
            if o is None or o.get("class") != "ATT" or "heading" not in o:
                return False
            heading.setdefault(o["seq"], {})[o["device"]] = o["heading"]
            both = heading.pop(o["seq"]) if len(heading[o["seq"]]) == 2 else None
            if both is None:
                return False
            diff = wrapped(both["turned"] - both["plain"])
            # Converged: ten pairs in a row within 3° (the same sensor, the body turned 90°
            # clockwise seen from above; the sim's slight tilt costs a fraction of a degree).
            settled.append(abs(wrapped(diff - 90.0)) < 3.0)
            return len(settled) >= 10 and all(settled[-10:])

        wait_until(turned_by_90, timeout=60, what="the turned sim's heading to be 90° on")

    def test_a_non_rotation_stops_the_start_naming_device_and_matrix(self):
        d = self.daemon(devices=["sim:?mount=" + NOT_A_ROTATION], start=False)
        d.start(wait=False)
        self.assertNotEqual(d.proc.wait(20), 0)
        log = d.read_log()
        self.assertIn("sim:?mount=" + NOT_A_ROTATION, log)
        self.assertIn("[[1,0,0],[0,1,0],[0,0,-1]] is not a rotation", log)
        self.assertIn("a reflection", log)

    def test_a_non_rotation_in_the_config_stops_the_start(self):
        d = self.daemon(config=self.config("2,0,0,0,2,0,0,0,2"), start=False)
        d.start(wait=False)
        self.assertNotEqual(d.proc.wait(20), 0)
        log = d.read_log()
        self.assertIn("device[1].mount", log)
        self.assertIn("[[2,0,0],[0,2,0],[0,0,2]] is not a rotation", log)

    def test_add_refuses_a_non_rotation_and_the_daemon_serves_on(self):
        d = self.daemon(devices=[SIM])
        c = self.client(d)
        r = c.request('?ADD={"uri":"sim:?seed=5&mount=%s"};' % NOT_A_ROTATION, "DEVICE", timeout=10)
        self.assertEqual(r["class"], "ERROR")
        self.assertIn("sim:?seed=5&mount=" + NOT_A_ROTATION, r["message"])
        self.assertIn("[[1,0,0],[0,1,0],[0,0,-1]] is not a rotation", r["message"])
        devs = c.request("?DEVICES;", "DEVICES")["devices"]
        self.assertEqual(len(devs), 1)
        r = c.request('?ADD={"uri":"sim:?seed=5&mount=upside-down"};', "DEVICE", timeout=10)
        self.assertEqual(r["class"], "DEVICE", r)
        devs = c.request("?DEVICES;", "DEVICES")["devices"]
        self.assertEqual(len(devs), 2)
        self.assertNotIn("mount", devs[0], "an identity mount is not shown")
        self.assertEqual(devs[1]["mount"], [[-1, 0, 0], [0, 1, 0], [0, 0, -1]])
        self.assertNotIn("mag_mount", devs[1], "the magnetometer follows the mount")

    def test_reload_with_a_non_rotation_keeps_the_running_config(self):
        d = self.daemon(config=self.config("rot-z-90"))
        c = self.client(d)
        self.assertEqual(len(c.request("?DEVICES;", "DEVICES")["devices"]), 2)
        with open(d.config_path, "w") as f:
            f.write(self.config("rot-z-90") + '[[device]]\nuri = "sim:?seed=4"\nmag_mount = "%s"\n'
                    % NOT_A_ROTATION)
        d.send_signal(signal.SIGHUP)
        wait_until(lambda: "reload refused" in d.read_log(), timeout=20, what="the refused reload")
        log = d.read_log()
        self.assertIn("device[2].mag_mount", log)
        self.assertIn("[[1,0,0],[0,1,0],[0,0,-1]]", log)
        self.assertEqual(len(c.request("?DEVICES;", "DEVICES")["devices"]), 2)
        self.assertIsNone(d.proc.poll())

    def test_lin_acc_at_rest_is_near_zero_and_only_for_who_asked(self):
        d = self.daemon(devices=[SIM + "&mount=x-forward-z-down"])
        asks = self.client(d)
        w = asks.request('?WATCH={"enable":true,"corrected":true,"lin_acc":true,"attitude":false};', "WATCH")
        self.assertTrue(w["lin_acc"])
        plain = self.client(d)
        w = plain.request('?WATCH={"enable":true,"corrected":true,"attitude":false};', "WATCH")
        self.assertNotIn("lin_acc", w)
        recent = []

        def at_rest():
            o = asks.until("IMU")
            self.assertEqual(o["kind"], "corrected")
            recent.append(math.sqrt(o["lin_acc_x"] ** 2 + o["lin_acc_y"] ** 2 + o["lin_acc_z"] ** 2))
            # The mean over half a second: sensor noise averages out, a wrong frame would not
            # (upside-down, gravity left in, would read 2 g).
            return len(recent) >= 50 and sum(recent[-50:]) / 50 < 0.2

        wait_until(at_rest, timeout=30, what="|lin_acc| near 0 at rest")
        for _ in range(20):
            o = plain.until("IMU")
            self.assertEqual(o["kind"], "corrected")
            self.assertIn("acc_x", o)
            self.assertNotIn("lin_acc_x", o)


if __name__ == "__main__":
    unittest.main()
