"""A serial IMU on a real pseudo-terminal: decoding through the daemon, unplug and replug."""
import functools
import os
import threading
import time
import unittest

from imud_harness import Client, DaemonTest


def vnymr(gyro_z):
    body = "VNYMR,+010.000,+000.000,+000.000,+0.2000,+0.0000,-0.4000,+00.000,+00.000,-09.807,+0.0000,+0.0000,%+.4f" % gyro_z
    cs = functools.reduce(lambda a, c: a ^ ord(c), body, 0)
    return ("$%s*%02X\r\n" % (body, cs)).encode()


class Feeder:
    """Plays a VectorNav at ~200 Hz into the master side of a pty."""

    def __init__(self, link, gyro_z=0.01):
        self.master, slave = os.openpty()
        self.slave_name = os.ttyname(slave)
        os.close(slave)
        if os.path.lexists(link):
            os.unlink(link)
        os.symlink(self.slave_name, link)
        self.stop = False
        self.gyro_z = gyro_z
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def run(self):
        while not self.stop:
            try:
                os.write(self.master, vnymr(self.gyro_z) * 2)
            except OSError:
                return
            time.sleep(0.01)

    def unplug(self):
        self.stop = True
        self.thread.join()
        os.close(self.master)


class SerialTest(DaemonTest):
    def test_vectornav_on_a_pty_then_unplug_and_replug_keeps_the_bias(self):
        link = os.path.join(self.tmp, "ttyIMU")
        feeder = Feeder(link)
        d = self.daemon()
        c = Client(d.socket)
        c.request('?WATCH={"enable":true,"raw":true,"corrected":false,"bias":true};', "WATCH")
        add = c.request('?ADD={"uri":"serial:%s?protocol=vectornav&baud=115200"};' % link, "DEVICE")
        self.assertEqual(add.get("class"), "DEVICE", add)
        imu = c.until("IMU", pred=lambda o: o["kind"] == "raw")
        self.assertAlmostEqual(imu["gyro_z"], 0.01 * 57.29577951308232, places=3)
        self.assertAlmostEqual(imu["acc_z"], -9.807, places=3)
        self.assertAlmostEqual(imu["mag_x"], 20.0, places=3)  # 0.2 Gauss = 20 µT
        time.sleep(5)  # at rest: the bias converges to the constant rate
        learned = Client(d.socket).request("?BIAS;", "BIAS")  # a fresh client: no backlog
        self.assertAlmostEqual(learned["gyro_z"], 0.573, delta=0.05)
        feeder.unplug()
        gone = c.until("DEVICE", timeout=5, pred=lambda o: o.get("state") == "vanished")
        self.assertIn("retrying", gone.get("message", ""))
        self.assertTrue(os.listdir(d.state_dir), "state not saved when the device vanished")
        feeder = Feeder(link)  # replug: a new pty behind the same name
        back = c.until("DEVICE", timeout=10, pred=lambda o: o.get("state") == "running")
        self.assertEqual(back["path"], link)
        after = Client(d.socket).request("?BIAS;", "BIAS")
        self.assertAlmostEqual(after["gyro_z"], learned["gyro_z"], delta=0.02)
        devs = c.request("?DEVICES;", "DEVICES")["devices"]
        self.assertGreaterEqual(devs[0]["stats"]["reconnects"], 1)
        feeder.unplug()

    def test_a_device_without_a_nominal_rate_reports_the_measured_one_and_watch_decimates_by_it(self):
        link = os.path.join(self.tmp, "ttyRATE")
        feeder = Feeder(link)  # two frames per ~10 ms write: 150-200 Hz
        self.addCleanup(feeder.unplug)
        d = self.daemon(devices=["serial:%s?protocol=vectornav&baud=115200" % link])
        time.sleep(1.5)
        dev = Client(d.socket).request("?DEVICES;", "DEVICES")["devices"][0]
        self.assertEqual(dev["rate"], 0.0)
        self.assertGreater(dev["measured_rate"], 80)
        self.assertLess(dev["measured_rate"], 260)
        c = Client(d.socket)
        c.request('?WATCH={"enable":true,"raw":true,"corrected":false,"attitude":false,"rate":10};', "WATCH")
        c.until("IMU")
        n, end = 0, time.monotonic() + 1.0
        while time.monotonic() < end:
            o = c.read(max(0.01, end - time.monotonic()))
            n += o is not None and o.get("class") == "IMU"
        self.assertGreaterEqual(n, 4)
        self.assertLessEqual(n, 25)  # not decimated: ~150-200
        c.close()

        w = Client(d.socket)
        w.request('?WATCH={"enable":true,"raw":false,"corrected":false,"attitude":false};', "WATCH")
        Client(d.socket).request('?REMOVE={"device":"%s"};' % link, "DEVICE")
        gone = w.until("DEVICE", pred=lambda o: o.get("event") == "remove")
        self.assertEqual(gone["message"], "removed")
        self.assertEqual(gone["state"], "stopped")
        w.close()

    def test_removed_then_added_again_restores_the_saved_bias(self):
        link = os.path.join(self.tmp, "ttyIMU")
        feeder = Feeder(link)
        d = self.daemon()
        d.imuctl("add", "serial:%s?protocol=vectornav" % link)
        time.sleep(5)
        before = float([l for l in d.imuctl("--json", "bias").stdout.splitlines()][0].split('"gyro_z":')[1].split(",")[0])
        self.assertAlmostEqual(before, 0.573, delta=0.05)
        d.imuctl("remove", link)
        d.imuctl("add", "serial:%s?protocol=vectornav" % link)
        out = d.imuctl("--json", "devices").stdout
        self.assertIn('"restored":true', out)
        c = Client(d.socket)
        c.request('?WATCH={"enable":true,"bias":true,"corrected":false};', "WATCH")
        first = c.until("BIAS")
        self.assertAlmostEqual(first["gyro_z"], before, delta=0.02)
        feeder.unplug()

    def test_garbage_at_the_wrong_baud_is_reported_silent(self):
        link = os.path.join(self.tmp, "ttyIMU")
        master, slave = os.openpty()
        os.symlink(os.ttyname(slave), link)
        d = self.daemon()
        c = Client(d.socket)
        c.request('?WATCH={"enable":true};', "WATCH")
        c.request('?ADD={"uri":"serial:%s?protocol=vectornav&silent_after=1"};' % link, "DEVICE")
        for _ in range(30):
            os.write(master, os.urandom(200))
            time.sleep(0.05)
        silent = c.until("DEVICE", timeout=5, pred=lambda o: o.get("state") == "silent")
        self.assertIn("wrong baud", silent["message"])
        stats = c.request("?DEVICES;", "DEVICES")["devices"][0]["stats"]
        self.assertGreater(stats["garbage_bytes"], 1000)
        self.assertEqual(stats["samples"], 0)
        os.close(master)
        os.close(slave)


if __name__ == "__main__":
    unittest.main()
