"""Calibration that ends stored and applied: imuctl calibrate gyro/accel/mag against the sim,
which knows its own true bias, offsets, scales and hard iron; the stored calibration across a
restart; --reset; refusals (motion, unprivileged peers, bad requests) that leave imud running.
"""
import json
import math
import os
import pty
import select
import subprocess
import time
import unittest

from imud_harness import IMUCTL, Client, DaemonTest, wait_until

G = 9.80665
# No temperature drift and no bias instability: the sim's gyro bias is exactly `bias=`.
STILL = "sim:?profile=still&temp_rise=0&bias_instability=0&bias=0.5,-0.3,0.2"
ACC_BIAS = (0.15, -0.25, 0.3)
ACC_SCALE = (1.02, 0.97, 1.01)
ACC_TRUTH = "accel_bias=%g,%g,%g&accel_scale=%g,%g,%g" % (ACC_BIAS + ACC_SCALE)
# 4.5 s per face: a 3 s pose of 0.5 s chunks fits whatever the chunks' phase (one chunk may
# straddle the turn); 200 Hz keeps the run short.
FACES = "sim:?profile=faces&face_time=4.5&rate=200&temp_rise=0&" + ACC_TRUTH
MAG_HARD = (20.0, -15.0, 10.0)
TUMBLE = "sim:?profile=tumble&rate=200&mag_hard=%g,%g,%g&mag_scale=1.05,1,0.95" % MAG_HARD


def calibration(d):
    return json.loads(d.imuctl("--json", "calibration").stdout)


def acc_norm_error(d):
    """| |acc| - g | of the daemon's latest IMU line (after the stored calibration)."""
    c = Client(d.socket)
    imu = c.request("?POLL;", "POLL")["imu"][0]
    c.close()
    return abs(math.sqrt(imu["acc_x"] ** 2 + imu["acc_y"] ** 2 + imu["acc_z"] ** 2) - G)


class GyroCalibration(DaemonTest):
    def test_bias_recovered_stored_and_set_as_prior(self):
        d = self.daemon(devices=[STILL])
        r = json.loads(d.imuctl("--json", "calibrate", "gyro", "--seconds", "2").stdout)
        self.assertTrue(r["stored"])
        # White noise of 0.01 deg/s/√Hz at 1 kHz: 0.32 deg/s per sample, 0.0071 deg/s for the
        # mean of 2000. The reply's σ says so, and the error stays within 5 σ of the truth.
        for meas, sigma, truth in zip(r["bias"], r["sigma"], (0.5, -0.3, 0.2)):
            self.assertGreater(sigma, 0.004)
            self.assertLess(sigma, 0.011)
            self.assertLess(abs(meas - truth), 5 * 0.0071, r)
        # The estimator's bias is the measured one from now on.
        b = Client(d.socket).request('?BIAS={"device":"sim0"}', "BIAS")
        for axis, meas in zip("xyz", r["bias"]):
            self.assertLess(abs(b["gyro_" + axis] - meas), 0.01, b)
        stored = calibration(d)["calibration"]["gyro"]
        self.assertEqual(stored["bias"], r["bias"])
        self.assertIn("T", stored["time"])

    def test_refused_when_the_device_moves(self):
        d = self.daemon(devices=["sim:?profile=motion"])
        r = d.imuctl("calibrate", "gyro", "--seconds", "1", check=False)
        self.assertEqual(r.returncode, 5, r.stdout + r.stderr)
        self.assertRegex(r.stderr, "moved|turned")
        self.assertNotIn("gyro", calibration(d)["calibration"])
        self.assertEqual(Client(d.socket).request("?VERSION;", "VERSION")["class"], "VERSION")


class AccelCalibration(DaemonTest):
    def test_six_faces_recover_offset_and_scale_and_survive_restart(self):
        d = self.daemon(devices=[FACES])
        r = d.imuctl("--json", "calibrate", "accel", "--yes", timeout=240)
        a = json.loads(r.stdout)["calibration"]["accel"]
        # Accel noise 300 µg/√Hz at 200 Hz: 0.042 m/s² per sample, 0.0017 m/s² for a 3 s pose
        # mean. Offsets within 0.01 m/s² and scales within 0.002 are about 5 σ.
        for meas, truth in zip(a["offset"], ACC_BIAS):
            self.assertLess(abs(meas - truth), 0.01, a)
        for meas, truth in zip(a["scale"], ACC_SCALE):
            self.assertLess(abs(meas - truth), 0.002, a)
        d.stop()
        # Same sim (same stable id) lying still on its +Z face, without noise so that one IMU
        # line tells: the stored calibration is applied to every sample, so |acc| is g to the
        # fit's error (< 0.03 m/s²); the raw error is ~0.4 m/s².
        d2 = self.daemon(devices=["sim:?profile=still&temp_rise=0&accel_noise=0&" + ACC_TRUTH],
                         state_dir=d.state_dir)
        self.assertIn("accel", calibration(d2)["calibration"])
        self.assertLess(acc_norm_error(d2), 0.03)
        d2.imuctl("calibration", "--reset", "--sensor", "accel")
        self.assertNotIn("accel", calibration(d2)["calibration"])
        # Forgotten at once: the raw error comes back (the next samples, not the last one).
        wait_until(lambda: acc_norm_error(d2) > 0.2, timeout=5, what="the raw |g| error")

    def test_extra_poses_recover_cross_axis_terms(self):
        # The six faces, then six cube corners: twelve poses, more than the nine unknowns of
        # the cross-axis model (an upper-triangular sensitivity, as the sim's).
        cross = (0.01, -0.015, 0.02)
        d = self.daemon(devices=["sim:?profile=poses&face_time=3&rate=200&temp_rise=0&%s&"
                                 "accel_cross=%g,%g,%g" % ((ACC_TRUTH,) + cross)])
        r = d.imuctl("--json", "calibrate", "accel", "--yes", "--pose-seconds", "2",
                     "--extra-poses", "6", timeout=300)
        a = json.loads(r.stdout)["calibration"]["accel"]
        self.assertIn("cross", a, a)
        k = a["cross"]
        # 2 s pose means at 200 Hz: 0.002 m/s² of noise, 2e-4 of g; 0.003 is over 10 σ.
        for got, want in zip((k[0][1], k[0][2], k[1][2]), cross):
            self.assertLess(abs(got - want), 0.003, a)
        self.assertEqual((k[1][0], k[2][0], k[2][1]), (0, 0, 0))
        for meas, truth in zip(a["scale"], ACC_SCALE):
            self.assertLess(abs(meas - truth), 0.002, a)
        for meas, truth in zip(a["offset"], ACC_BIAS):
            self.assertLess(abs(meas - truth), 0.01, a)

    def test_a_human_at_a_terminal_is_guided(self):
        """On a terminal: the face to put up, Enter awaited, a progress bar while it collects."""
        d = self.daemon(devices=[FACES.replace("face_time=4.5", "face_time=3.5")])
        master, slave = pty.openpty()
        p = subprocess.Popen([IMUCTL, "--socket", d.socket, "calibrate", "accel", "--pose-seconds",
                              "2", "--timeout", "120"], stdin=slave, stdout=slave, stderr=slave)
        os.close(slave)
        out, prompts = b"", 0
        try:
            while True:
                ready, _, _ = select.select([master], [], [], 60)
                self.assertTrue(ready, out.decode(errors="replace"))
                try:
                    chunk = os.read(master, 4096)
                except OSError:  # EIO: imuctl closed the terminal
                    break
                if not chunk:
                    break
                out += chunk
                while out.count(b"press Enter") > prompts:
                    prompts += 1
                    os.write(master, b"\n")
        finally:
            os.close(master)
            rc = p.wait(timeout=30)
        text = out.decode(errors="replace")
        self.assertEqual(rc, 0, text)
        self.assertEqual(prompts, 6, text)
        self.assertIn("+Z up", text)
        self.assertRegex(text, r"\[#{30}\] 100 %")
        self.assertIn("stored and applied", text)


class MagCalibration(DaemonTest):
    def test_live_recovers_hard_iron_and_applies_it(self):
        d = self.daemon(devices=[TUMBLE])
        r = json.loads(d.imuctl("--json", "calibrate", "mag", "--live", "--seconds", "20",
                                timeout=120).stdout)
        m = r["calibration"]["mag"]
        self.assertGreaterEqual(r["coverage"], 0.6)
        # Noise 0.3 µT per reading over thousands of readings spread over the sphere: the
        # centre is known to far better than 1 µT; the sim's soft iron is diagonal and exact.
        for meas, truth in zip(m["hard_iron"], MAG_HARD):
            self.assertLess(abs(meas - truth), 1.0, m)
        self.assertLess(m["residual"], 1.0)
        self.assertAlmostEqual(m["field_ut"], 48, delta=3)
        # Applied at once: the estimator's mag parameters are the fit's.
        ctl = Client(d.socket).request('?GET={"device":"sim0","name":"mag_hard_x"}', "CONTROLS")
        self.assertAlmostEqual(ctl["controls"][0]["value"], m["hard_iron"][0], places=6)

    def test_imud_conf_values_win(self):
        d = self.daemon(devices=[TUMBLE], params=["mag_hard_x=1.5"])
        soft = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
        line = '?CALIBRATION={"device":"sim0","mag":{"hard_iron":[9,9,9],"soft_iron":%s,' \
               '"residual":0.1,"field_ut":48}}' % json.dumps(soft)
        r = Client(d.socket).request(line, "CALIBRATION")
        self.assertTrue(r["mag_overridden"], r)
        self.assertEqual(r["calibration"]["mag"]["hard_iron"], [9, 9, 9])
        ctl = Client(d.socket).request('?GET={"device":"sim0","name":"mag_hard_x"}', "CONTROLS")
        self.assertEqual(ctl["controls"][0]["value"], 1.5)

    def test_stored_mag_applied_after_restart_in_the_body_frame(self):
        uri = "sim:?profile=still&mount=rot-z-90"
        d = self.daemon(devices=[uri])
        soft = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
        line = '?CALIBRATION={"device":"sim0","mag":{"hard_iron":[9,2,3],"soft_iron":%s,' \
               '"residual":0.1,"field_ut":48}}' % json.dumps(soft)
        self.assertEqual(Client(d.socket).request(line, "CALIBRATION")["class"], "CALIBRATION")
        d.stop()
        d2 = self.daemon(devices=[uri], state_dir=d.state_dir)
        ctl = Client(d2.socket).request('?GET={"device":"sim0"}', "CONTROLS")
        values = {c["name"]: c["value"] for c in ctl["controls"]}
        # Stored in the sensor frame; rot-z-90 turns sensor x to body y and sensor y to -x.
        self.assertAlmostEqual(values["mag_hard_x"], -2)
        self.assertAlmostEqual(values["mag_hard_y"], 9)
        self.assertAlmostEqual(values["mag_hard_z"], 3)


class StoredCalibration(DaemonTest):
    def test_survives_restart_and_reset_forgets(self):
        d = self.daemon(devices=[STILL])
        d.imuctl("calibrate", "gyro", "--seconds", "1")
        d.stop()
        d2 = self.daemon(devices=[STILL], state_dir=d.state_dir)
        self.assertIn("gyro", calibration(d2)["calibration"])
        out = d2.imuctl("calibration").stdout
        self.assertIn("gyro   bias", out)
        d2.imuctl("calibration", "--reset")
        self.assertEqual(calibration(d2)["calibration"], {"version": 1})
        d2.stop()
        d3 = self.daemon(devices=[STILL], state_dir=d.state_dir)
        self.assertEqual(calibration(d3)["calibration"], {"version": 1})
        # The state file stays one of ours (versioned object, estimator state beside it).
        files = [f for f in os.listdir(d.state_dir) if f.endswith(".json")]
        with open(os.path.join(d.state_dir, files[0])) as f:
            doc = json.load(f)
        self.assertIn("estimator", doc)

    def test_bad_and_unprivileged_requests_get_errors(self):
        d = self.daemon(devices=[STILL])
        c = Client(d.socket)
        for line, words in [
            ('?CALIBRATE={"device":"sim0"}', "sensor"),
            ('?CALIBRATE={"device":"sim0","sensor":"gyro","seconds":-1}', "seconds"),
            ('?CALIBRATE={"device":"nope","sensor":"gyro"}', "no device"),
            ('?CALIBRATE={"device":"sim0","sensor":"gyro","colour":1}', "unknown key"),
            ('?CALIBRATION={}', "device"),
            ('?CALIBRATION={"device":"sim0","accel":{"offset":[1,2]}}', "offset"),
            ('?CALIBRATION={"device":"sim0","mag":{"hard_iron":[0,0,0],"soft_iron":[[0,0,0],'
             '[0,0,0],[0,0,0]]}}', "singular"),
            ('?CALIBRATION={"device":"sim0","reset":"yes"}', "reset"),
        ]:
            r = c.request(line, "CALIBRATION" if "CALIBRATION=" in line else "CALIBRATE")
            self.assertEqual(r["class"], "ERROR", line)
            self.assertIn(words, r["message"], line)
        os.chmod(d.socket, 0o666)
        for args in (["calibrate", "gyro", "--seconds", "1"], ["calibration"]):
            r = d.imuctl(*args, check=False, user=65534)
            self.assertEqual(r.returncode, 5, r.stdout + r.stderr)
            self.assertIn("permission denied", r.stderr)
        self.assertEqual(c.request("?DEVICES;", "DEVICES")["devices"][0]["state"], "running")

    def test_stop_during_a_collection_is_prompt(self):
        d = self.daemon(devices=[STILL])
        c = Client(d.socket)
        c.send('?CALIBRATE={"device":"sim0","sensor":"gyro","seconds":120}')
        # A round trip of another client: the server has read the request by then.
        Client(d.socket).request("?DEVICES;", "DEVICES")
        start = time.monotonic()
        self.assertEqual(d.stop(), 0)
        self.assertLess(time.monotonic() - start, 8)
        # Its client got an answer before the socket closed (or the close itself).
        try:
            r = c.until("ERROR", timeout=2)
            self.assertIn("stopping", r["message"])
        except EOFError:
            pass


if __name__ == "__main__":
    unittest.main()
