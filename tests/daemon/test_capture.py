"""The flight recorder ([capture], --capture, ?CAPTURE): real imud processes, real files.

Capture through SIGKILL and replay of what was written; rotation by size with max_files; a
capture whose storage fails (a full tmpfs as root, a FIFO in place of the device's folder
otherwise) costs a WATCH client nothing; imuctl capture start/stop/status; bad [capture]."""
import csv
import glob
import gzip
import json
import math
import os
import signal
import subprocess
import unittest

from imud_harness import IMUCTL, Client, Daemon, DaemonTest, wait_until

SIM = "sim:?rate=500&seed=16"
HEADER = ("t_s,gyr_x_rad_s,gyr_y_rad_s,gyr_z_rad_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2,"
          "mag_x_uT,mag_y_uT,mag_z_uT,temp_c,seq,time")


def capture_files(folder):
    return sorted(glob.glob(os.path.join(folder, "*.csv")) + glob.glob(os.path.join(folder, "*.csv.gz")))


def complete_rows(path):
    """The rows of a capture file that end in a newline (a torn last line is left out)."""
    with (gzip.open(path, "rt", newline="") if path.endswith(".gz") else open(path, newline="")) as f:
        text = f.read()
    lines = text.split("\n")
    if not text.endswith("\n"):
        lines = lines[:-1]  # torn, or empty
    return [r for r in csv.DictReader(line for line in lines if line)]


def row_count(folder):
    return sum(len(complete_rows(p)) for p in capture_files(folder))


def device(d, name="sim0"):
    c = Client(d.socket)
    try:
        for dev in c.request("?DEVICES;", "DEVICES")["devices"]:
            if dev["path"] == name:
                return dev
    finally:
        c.close()
    return None


def capture_status(d):
    return json.loads(d.imuctl("--json", "capture", "status").stdout)


class CaptureTest(DaemonTest):
    def second_daemon(self, devices):
        work = os.path.join(self.tmp, "second")
        os.makedirs(work, exist_ok=True)
        d = Daemon(work, devices=devices)
        self.daemons.append(d)
        return d.start()

    def test_sigkill_leaves_files_replay_reads(self):
        cap = os.path.join(self.tmp, "cap")
        d = self.daemon(devices=[SIM], extra=["--capture", cap])
        folder = os.path.join(cap, "sim0")
        wait_until(lambda: os.path.isdir(folder) and row_count(folder) >= 1500, what="1500 captured rows")
        self.assertEqual(device(d)["capture"], "writing")
        d.proc.kill()  # SIGKILL: no flush, no close
        d.proc.wait()
        files = capture_files(folder)
        self.assertTrue(files)
        for p in files:
            with open(p) as f:
                self.assertEqual(f.readline().rstrip("\n"), HEADER)
        rows = [r for p in files for r in complete_rows(p)]
        seqs = [int(r["seq"]) for r in rows]
        self.assertEqual(seqs, list(range(len(seqs))), "seq continuous from 0")
        self.assertTrue(all(r["time"].endswith("Z") for r in rows))
        # A power cut may leave a torn last line: the reader reports it and keeps the rest.
        last = files[-1]
        with open(last, "a") as f:
            f.write("99999.000000001,0.1,0.2")
        r = subprocess.run([IMUCTL, "process", last, "-o", os.devnull], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("torn last line", r.stderr)

        # The folder as one stream, in a second daemon: every complete row, in order.
        d2 = self.second_daemon(["replay:%s?speed=max" % folder])
        wait_until(lambda: (device(d2, folder) or {}).get("state") == "ended", what="the replay to end")
        dev = device(d2, folder)
        self.assertEqual(dev["samples"], len(rows))
        self.assertEqual(dev["stats"]["lines_bad"], 1, dev)  # the torn line, skipped

    def test_replayed_values_match_the_capture(self):
        cap = os.path.join(self.tmp, "cap")
        d = self.daemon(devices=[SIM], extra=["--capture", cap])
        folder = os.path.join(cap, "sim0")
        wait_until(lambda: os.path.isdir(folder) and row_count(folder) >= 300, what="300 captured rows")
        d.stop()
        rows = [r for p in capture_files(folder) for r in complete_rows(p)]
        d2 = self.second_daemon(["replay:%s?speed=1" % folder])
        c = Client(d2.socket)
        c.send('?WATCH={"enable":true,"raw":true,"corrected":false};')
        got = []
        while len(got) < 200:
            o = c.until("IMU", timeout=10)
            got.append(o)
        c.close()
        first = got[0]["seq"]
        self.assertEqual([o["seq"] for o in got], list(range(first, first + len(got))))
        for o in got:
            r = rows[o["seq"]]
            # (the protocol writes 6 decimals)
            self.assertAlmostEqual(o["acc_z"], float(r["acc_z_m_s2"]), delta=1e-6)
            self.assertAlmostEqual(o["gyro_x"], math.degrees(float(r["gyr_x_rad_s"])), delta=1e-6)

    def test_rotation_by_size_keeps_max_files(self):
        cap = os.path.join(self.tmp, "cap")
        conf = '[capture]\ndir = "%s"\nmax_bytes = 4096\nmax_files = 3\n' % cap
        d = self.daemon(devices=[SIM], config=conf)
        wait_until(lambda: [s for s in capture_status(d)["devices"] if s["files"] >= 8], what="8 files opened")
        folder = os.path.join(cap, "sim0")
        files = capture_files(folder)
        self.assertLessEqual(len(files), 3)
        self.assertGreaterEqual(len(files), 2)
        d.stop()
        files = capture_files(folder)
        self.assertLessEqual(len(files), 3)
        seqs = []
        for p in files:
            self.assertLessEqual(os.path.getsize(p), 4096)
            with open(p) as f:
                self.assertEqual(f.readline().rstrip("\n"), HEADER)
            seqs += [int(r["seq"]) for r in complete_rows(p)]
        # The oldest files went, the rest is one continuous stretch, in name order.
        self.assertGreater(seqs[0], 0)
        self.assertEqual(seqs, list(range(seqs[0], seqs[0] + len(seqs))))

    def test_gzip_compresses_closed_files_that_replay_and_process_read(self):
        cap = os.path.join(self.tmp, "cap")
        conf = '[capture]\ndir = "%s"\nmax_bytes = 8192\ncompress = "gzip"\n' % cap
        d = self.daemon(devices=[SIM], config=conf)
        folder = os.path.join(cap, "sim0")
        wait_until(lambda: len(glob.glob(os.path.join(folder, "*.csv.gz"))) >= 4, what="4 compressed files")
        d.proc.kill()  # the open file stays plain CSV, readable after the crash
        d.proc.wait()
        files = capture_files(folder)
        self.assertTrue(files[-1].endswith(".csv"), files[-1])
        self.assertTrue(all(f.endswith(".csv.gz") for f in files[:-1]))
        rows = [r for p in files for r in complete_rows(p)]
        self.assertEqual([int(r["seq"]) for r in rows], list(range(len(rows))))
        r = subprocess.run([IMUCTL, "process", files[0], "-o", os.devnull], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        d2 = self.second_daemon(["replay:%s?speed=max" % folder])
        wait_until(lambda: (device(d2, folder) or {}).get("state") == "ended", what="the replay to end")
        self.assertEqual(device(d2, folder)["samples"], len(rows))

    def _failing_storage(self):
        """A capture folder whose writes fail: a full 64 KiB tmpfs as root, else a FIFO in place
        of the device's folder. Returns (cap dir, a function that makes writing work again)."""
        cap = os.path.join(self.tmp, "cap")
        os.mkdir(cap)
        if os.geteuid() == 0 and subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", cap]).returncode == 0:
            self.addCleanup(subprocess.run, ["umount", "-l", cap])
            with open(os.path.join(cap, "filler"), "wb") as f:
                try:
                    f.write(b"x" * (1 << 20))
                except OSError:
                    pass
            return cap, lambda: os.unlink(os.path.join(cap, "filler"))
        fifo = os.path.join(cap, "sim0")
        os.mkfifo(fifo)

        def heal():
            os.unlink(fifo)
        return cap, heal

    def test_failing_storage_costs_clients_nothing(self):
        cap, heal = self._failing_storage()
        d = self.daemon(devices=["sim:?rate=400&seed=3"], extra=["--capture", cap])
        c = Client(d.socket)
        c.request('?WATCH={"enable":true,"raw":true,"corrected":false};', "WATCH")
        seqs = []
        while len(seqs) < 1200:  # three seconds of samples
            seqs.append(c.until("IMU", timeout=10)["seq"])
        self.assertEqual(seqs, list(range(seqs[0], seqs[0] + len(seqs))), "every sample reached the client")
        dev = wait_until(lambda: (lambda v: v if v["capture_dropped"] > 500 else None)(device(d)),
                         what="capture_dropped to grow")
        self.assertEqual(dev["capture"], "failed")
        self.assertEqual(dev["dropped"], 0)
        st = capture_status(d)["devices"][0]
        self.assertIn("error", st)
        self.assertEqual(d.read_log().count("dropping its records"), 1, "logged once")
        heal()  # writing works again: the capture recovers by itself
        wait_until(lambda: capture_status(d)["devices"][0]["records"] > 100, what="records after recovery")
        self.assertEqual(device(d)["capture"], "writing")
        self.assertIn("writing again", d.read_log())
        more = [c.until("IMU", timeout=10)["seq"] for _ in range(200)]
        self.assertEqual(more, list(range(more[0], more[0] + 200)))
        c.close()

    def test_imuctl_capture_start_stop_status(self):
        d = self.daemon(devices=[SIM, "sim:?rate=100&seed=2"])
        self.assertIn("capture off", d.imuctl("capture", "status").stdout)
        r = d.imuctl("capture", "start", check=False)
        self.assertEqual(r.returncode, 5)  # no dir configured
        self.assertIn("dir", r.stderr)
        cap = os.path.join(self.tmp, "cap")
        out = d.imuctl("capture", "start", "--dir", cap, "sim0").stdout
        self.assertIn("capture on", out)
        wait_until(lambda: [s for s in capture_status(d)["devices"] if s["records"] > 200], what="records")
        out = d.imuctl("capture", "status").stdout
        self.assertIn("DROPPED", out)
        self.assertIn("sim0", out)
        self.assertIn(os.path.join(cap, "sim0"), out)
        self.assertFalse(os.path.exists(os.path.join(cap, "sim1")), "only the named device")
        self.assertNotIn("capture", device(d, "sim1"))
        self.assertEqual(device(d, "sim0")["capture_dropped"], 0)
        st = json.loads(d.imuctl("--json", "capture", "stop").stdout)
        self.assertFalse(st["active"])
        written = st["devices"][0]["records"]
        self.assertEqual(row_count(os.path.join(cap, "sim0")), written, "every record is in the files")
        self.assertEqual(st["devices"][0]["state"], "stopped")
        # A start without names captures every device again (not the last start's choice).
        d.imuctl("capture", "start", "--dir", cap)
        wait_until(lambda: os.path.isdir(os.path.join(cap, "sim1")), what="sim1 captured too")
        self.assertEqual(sorted(s["device"] for s in capture_status(d)["devices"]), ["sim0", "sim1"])
        # Unprivileged peers may not: ?CAPTURE changes the daemon.
        if os.geteuid() == 0:
            os.chmod(d.socket, 0o666)
            r = d.imuctl("capture", "start", "--dir", cap, user=65534, check=False)
            self.assertIn("permission denied", r.stderr)

    def test_as_root_dropped_to_a_user_it_still_rotates(self):
        if os.geteuid() != 0:
            self.fail("this test needs root (CI runs as root)")
        cap = os.path.join(self.tmp, "cap")
        conf = '[capture]\ndir = "%s"\nmax_bytes = 2048\nmax_files = 2\n' % cap
        d = self.daemon(devices=[SIM], config=conf, user="nobody")
        wait_until(lambda: [s for s in capture_status(d)["devices"] if s["files"] >= 4], what="4 files opened")
        self.assertEqual(device(d)["capture"], "writing")
        for p in capture_files(os.path.join(cap, "sim0")):
            self.assertEqual(os.stat(p).st_uid, 65534)

    def test_bad_capture_config_is_a_clear_error(self):
        cases = [
            ('[capture]\ndir = "relative/dir"\n', "imud.conf:2:7", "capture.dir"),
            ('[capture]\ndir = "/tmp/x"\nmax_bytes = 10\n', "imud.conf:3:13", "capture.max_bytes"),
            ('[capture]\ndir = "/tmp/x"\nmax_files = -1\n', "imud.conf:3:13", "capture.max_files"),
            ('[capture]\ndir = "/tmp/x"\ndevices = "sim0"\n', "imud.conf:3:11", "capture.devices"),
            ('[capture]\ndir = "/tmp/x"\nmaxbytes = 4096\n', "imud.conf:3", "maxbytes"),
            ('[capture]\nmax_files = 3\n', "imud.conf:1", "dir"),
            ('[capture]\ndir = "/tmp/x"\ncompress = "zstd"\n', "imud.conf:3:12", "capture.compress"),
        ]
        for conf, where, key in cases:
            with self.subTest(conf=conf):
                d = self.daemon(devices=[SIM], config=conf, start=False)
                d.start(wait=False)
                d.proc.wait(10)
                self.assertEqual(d.proc.returncode, 1)
                log = d.read_log().splitlines()[-1]
                self.assertIn(where, log)
                self.assertIn(key, log)


if __name__ == "__main__":
    unittest.main()
