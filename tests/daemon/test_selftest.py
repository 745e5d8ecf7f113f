"""imuctl selftest and ?SELFTEST against the real daemon with a still sim:.

The sim knows its own noise (devices/sim/sim_model.hpp: per-sample sigma = density * sqrt(rate))
and paces its samples on CLOCK_MONOTONIC, so the report's noise density must come back as the
configured one and its rate error as ~0 ppm. Tolerances:
- noise density 10 %: the successive-difference sigma of N white samples has a relative
  standard error of sqrt(3 / (4 N)), 1.9 % at N = 2000 (10 s at 200 Hz): 10 % is > 5 sigma;
- rate 2000 ppm: the sim is exact; what is left is the slope error of the arrival times over
  10 s (delivery in estimator batches, a few ms of jitter: tens of ppm), with room for a loaded
  machine, and still 5 x tighter than the +-1 % pass limit.
"""
import os
import re
import unittest

from imud_harness import Client, DaemonTest

GYRO_ND = 0.02     # deg/s/sqrt(Hz): 2 x the sim's default (the limit is 3 x)
ACCEL_ND = 200.0   # ug/sqrt(Hz)
RATE = 200
STILL = ("sim:?profile=still&rate=%d&gyro_noise=%g&accel_noise=%g&temp_rise=0&bias_instability=0"
         "&mag=false&seed=5" % (RATE, GYRO_ND, ACCEL_ND))


def table_rows(report, heading):
    """The body rows of the first Markdown table under `## heading`, as lists of cells."""
    part = report.split("## " + heading, 1)[1].split("\n## ", 1)[0]
    rows = [l for l in part.splitlines() if l.startswith("|")][2:]
    return [[c.strip() for c in r.strip("|").split("|")] for r in rows]


class SelftestTest(DaemonTest):
    def test_report_of_a_still_sim(self):
        d = self.daemon(devices=[STILL])
        out = os.path.join(self.tmp, "report")
        r = d.imuctl("selftest", "--seconds", "10", "--out", out, check=False, timeout=90)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        with open(os.path.join(out, "report.md")) as f:
            report = f.read()
        # The verdict lines come first, before any figure.
        head = report.split("\n## ", 1)[0]
        self.assertIn("**PASS**", head)
        self.assertIn("SKIP chip self-test: not available", head)
        for check in ("gyro noise density", "accel noise density", "sample rate", "dropped 0, rejected 0",
                      "temperature"):
            self.assertRegex(head, r"- PASS [^\n]*" + re.escape(check), check)
        noise = table_rows(report, "Noise density")
        self.assertEqual([r[0] for r in noise], ["x", "y", "z"])
        for axis, gyro, accel in noise:
            self.assertAlmostEqual(float(gyro) / GYRO_ND, 1.0, delta=0.10, msg="gyro " + axis)
            self.assertAlmostEqual(float(accel) / ACCEL_ND, 1.0, delta=0.10, msg="accel " + axis)
        (nominal, host, ppm, stamps), = table_rows(report, "Sample rate")
        self.assertEqual(float(nominal), RATE)
        self.assertLess(abs(float(ppm)), 2000, report)
        # Allan: N (deg/sqrt(h)) is the white noise density again: 0.02 deg/s/sqrt(Hz) * 60.
        for row in table_rows(report, "Allan deviation (gyro)"):
            self.assertAlmostEqual(float(row[1]) / (GYRO_ND * 60), 1.0, delta=0.25, msg=str(row))
        self.assertIn("![Allan deviation](allan.png)", report)
        with open(os.path.join(out, "allan.png"), "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        self.assertIsNone(d.proc.poll())

    def test_a_noisy_sensor_fails_with_exit_6_and_prints_the_report(self):
        d = self.daemon(devices=[STILL.replace("gyro_noise=%g" % GYRO_ND, "gyro_noise=0.05")])
        r = d.imuctl("selftest", "--seconds", "3", check=False, timeout=60)
        self.assertEqual(r.returncode, 6, r.stdout + r.stderr)
        self.assertIn("**FAIL**", r.stdout)
        self.assertRegex(r.stdout, r"- FAIL gyro noise density x 0\.0[45]")
        self.assertRegex(r.stdout, r"- PASS accel noise density")
        self.assertIn("1 check failed", r.stderr)

    def test_selftest_request_on_the_sim_and_its_errors(self):
        d = self.daemon(devices=[STILL, "sim:?rate=50&seed=2"])
        c = Client(d.socket)
        e = c.request('?SELFTEST={"device":"sim0"};', "SELFTEST")
        self.assertEqual(e["class"], "ERROR", e)
        self.assertIn("no chip self-test", e["message"])
        e = c.request('?SELFTEST={"device":"nosuch"};', "SELFTEST")
        self.assertIn("no device 'nosuch'", e["message"])
        e = c.request("?SELFTEST;", "SELFTEST")
        self.assertIn('needs "device"', e["message"])
        e = c.request('?SELFTEST={"device":"sim0","x":1};', "SELFTEST")
        self.assertIn('unknown key "x"', e["message"])
        # The connection and the daemon go on.
        self.assertEqual(len(c.request("?DEVICES;", "DEVICES")["devices"]), 2)
        c.close()
        self.assertIsNone(d.proc.poll())

    def test_unprivileged_selftest_is_refused_and_reported(self):
        d = self.daemon(devices=[STILL])
        os.chmod(d.socket, 0o666)
        r = d.imuctl("selftest", "--seconds", "2", check=False, user=65534, timeout=60)
        self.assertEqual(r.returncode, 6, r.stdout + r.stderr)
        self.assertRegex(r.stdout, r"- FAIL chip self-test: not run: permission denied")
        # The passive checks still ran, and the daemon serves on.
        self.assertRegex(r.stdout, r"- PASS sample rate")
        c = Client(d.socket)
        self.assertEqual(c.request("?DEVICES;", "DEVICES")["devices"][0]["state"], "running")
        c.close()


if __name__ == "__main__":
    unittest.main()
