"""The wall-clock "time" of every IMU, ATT and BIAS object (and of imuctl record's rows): the
host's CLOCK_REALTIME at the sample's own CLOCK_MONOTONIC instant t_ns."""
import csv
import datetime
import os
import re
import subprocess
import time
import unittest

from imud_harness import IMUCTL, Client, DaemonTest

SIM = "sim:?rate=200&seed=3"
ISO_UTC = re.compile(r"^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{6}Z$")
ISO_TAI = re.compile(r"^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{6}$")
TOLERANCE_NS = 50_000_000  # the 50 ms


def iso_ns(text):
    """ISO 8601 with six decimals (and an optional Z) as integer ns since the epoch."""
    whole, frac = text.rstrip("Z").split(".")
    t = datetime.datetime.strptime(whole, "%Y-%m-%dT%H:%M:%S").replace(tzinfo=datetime.timezone.utc)
    return int(t.timestamp()) * 1_000_000_000 + int(frac) * 1000


def host_offset_ns():
    """CLOCK_REALTIME − CLOCK_MONOTONIC now, the realtime read bracketed by two monotonic ones."""
    m1 = time.clock_gettime_ns(time.CLOCK_MONOTONIC)
    r = time.clock_gettime_ns(time.CLOCK_REALTIME)
    m2 = time.clock_gettime_ns(time.CLOCK_MONOTONIC)
    return r - (m1 + m2) // 2


def host_tai_offset_s():
    """TAI − UTC as the kernel knows it (0: unknown)."""
    d = time.clock_gettime_ns(time.CLOCK_TAI) - time.clock_gettime_ns(time.CLOCK_REALTIME)
    return round(d / 1e9)


class WallClockTimeTest(DaemonTest):
    def test_imu_att_bias_carry_the_time_of_their_own_instant(self):
        d = self.daemon(devices=[SIM])
        c = Client(d.socket)
        c.request('?WATCH={"enable":true,"raw":true,"corrected":true,"attitude":true,"bias":true};', "WATCH")
        objs = []
        while len(objs) < 4 * 200:  # about a second of the 200 Hz sim, all four streams
            o = c.read(5.0)
            self.assertIsNotNone(o, "no samples")
            if o.get("class") in ("IMU", "ATT", "BIAS"):
                objs.append(o)
        offset = host_offset_ns()
        tai = host_tai_offset_s()
        by_seq = {}
        for o in objs:
            key = "%s %s" % (o["class"], o.get("kind", ""))
            self.assertRegex(o["time"], ISO_UTC, key)
            # The host's wall clock at the sample's t_ns (both clocks read here, now).
            self.assertLess(abs(iso_ns(o["time"]) - (o["t_ns"] + offset)), TOLERANCE_NS, o)
            if tai:
                self.assertRegex(o["time_tai"], ISO_TAI, key)
                self.assertEqual(iso_ns(o["time_tai"]) - iso_ns(o["time"]), tai * 1_000_000_000)
            else:
                self.assertNotIn("time_tai", o)
            by_seq.setdefault(o["seq"], set()).add(o["time"])
        # The four objects of one sample carry one time: the sample's, not each line's sending.
        self.assertTrue(all(len(t) == 1 for t in by_seq.values()), by_seq)

        # Consecutive samples: time advances as t_ns does (to the microsecond of the format,
        # plus what an NTP slew could change in a second: at most 0.5 ms).
        raw = [o for o in objs if o["class"] == "IMU" and o["kind"] == "raw"]
        self.assertGreater(len(raw), 150)
        for a, b in zip(raw, raw[1:]):
            self.assertGreater(b["t_ns"], a["t_ns"])
            dt, dtime = b["t_ns"] - a["t_ns"], iso_ns(b["time"]) - iso_ns(a["time"])
            # The two truncations to µs (< 2 µs), plus the offset's own read uncertainty when a
            # new read lands between them (half a bracket, at most 10 µs) and an NTP slew
            # (0.5 ms/s) over dt.
            self.assertLess(abs(dtime - dt), 2000 + 10_000 + dt // 2000, (a, b))
        span = raw[-1]["t_ns"] - raw[0]["t_ns"]
        self.assertLess(abs(iso_ns(raw[-1]["time"]) - iso_ns(raw[0]["time"]) - span), 600_000)

        # POLL's latest estimate keeps its sample's time, however late it is asked for.
        c.request('?WATCH={"enable":false};', "WATCH")
        poll = c.request("?POLL;", "POLL")
        att = poll["att"][0]
        self.assertLess(abs(iso_ns(att["time"]) - (att["t_ns"] + host_offset_ns())), TOLERANCE_NS)
        c.close()

    def test_record_writes_the_time_column_and_the_log_reads_back(self):
        d = self.daemon(devices=[SIM])
        rec = os.path.join(self.tmp, "rec.csv")
        d.imuctl("record", rec, "-n", "100")
        offset = host_offset_ns()
        with open(rec) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), 100)
        for r in rows:
            self.assertRegex(r["time"], ISO_UTC)
            t_ns = round(float(r["t_s"]) * 1e9)
            self.assertLess(abs(iso_ns(r["time"]) - (t_ns + offset)), TOLERANCE_NS, r)
        # imuctl process and replay: read it (the text column is ignored there).
        out = os.path.join(self.tmp, "out.csv")
        p = subprocess.run([IMUCTL, "process", rec, "-o", out], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(out) as f:
            self.assertEqual(len(list(csv.DictReader(f))), 100)
        c = Client(d.socket)
        c.request('?WATCH={"enable":true,"raw":true};', "WATCH")
        added = c.request('?ADD={"uri":"replay:%s?speed=max","name":"again"};' % rec, "DEVICE")
        self.assertEqual(added.get("class"), "DEVICE", added)
        last = c.until("IMU", timeout=30, pred=lambda o: o["device"] == "again" and o["seq"] == 99)
        self.assertRegex(last["time"], ISO_UTC)  # replayed samples: the time of the replay
        # Asked after the end, POLL gives the last sample with the time it had when streamed:
        # the sample's own, not the time of the reply.
        c.request('?WATCH={"enable":false};', "WATCH")
        poll = c.request("?POLL;", "POLL")
        imu = [o for o in poll["imu"] if o["device"] == "again"]
        att = [o for o in poll["att"] if o["device"] == "again"]
        self.assertEqual([o["seq"] for o in imu], [last["seq"]])
        self.assertEqual(imu[0]["time"], last["time"])
        self.assertEqual(att[0]["time"], last["time"])
        c.close()


if __name__ == "__main__":
    unittest.main()
