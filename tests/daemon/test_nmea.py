"""The NMEA 0183 output of the real imud on sim: devices (docs/outputs.md "NMEA 0183").

Sentences are received on loopback UDP sockets and a TCP client, parsed with python3-nmea2
(pynmea2, checksums checked), and fed to Debian's gpsd 3.22 (package gpsd) reading
udp://127.0.0.1:PORT, watched with gpspipe (package gpsd-clients). Proves: every sentence has a
valid checksum, CRLF and at most 82 characters; HDG/HDM carry the heading the socket's ATT says;
no heading sentence for a device without a magnetometer while ROT/XDR still come; no HDT (no
declination yet); the rate; the TCP listener; the counters in ?DEVICES and imuctl status; gpsd
recognises imud's stream as NMEA 0183 and relays every sentence; bad settings are refused.
"""
import os
import signal
import socket
import subprocess
import time
import unittest

from imud_harness import Client, DaemonTest, free_port, need, wait_until

try:
    import pynmea2
except ImportError:  # the test fails below, naming the package
    pynmea2 = None

SIM = "sim:?rate=200&seed=5"
MAX_SENTENCE = 82


def need_pynmea2():
    if pynmea2 is None:
        raise AssertionError("pynmea2 is missing: install Debian's python3-nmea2 (tools/install-deps.sh)")
    return pynmea2


class UdpReceiver:
    def __init__(self):
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.port = self.sock.getsockname()[1]

    def sentences(self, count, timeout=30.0):
        """`count` datagrams (each one sentence), as bytes."""
        out = []
        end = time.monotonic() + timeout
        while len(out) < count:
            left = end - time.monotonic()
            if left <= 0:
                raise AssertionError("only %d of %d NMEA datagrams within %.0f s: %s" % (len(out), count, timeout, out[-5:]))
            self.sock.settimeout(left)
            try:
                out.append(self.sock.recv(4096))
            except socket.timeout:
                pass
        return out

    def close(self):
        self.sock.close()


def kind(sentence):
    return sentence[3:6].decode()  # "$HCHDM,..." -> "HDM"


class NmeaTest(DaemonTest):
    def setUp(self):
        super().setUp()
        self.nmea = need_pynmea2()

    def check_sentence(self, raw):
        self.assertTrue(raw.endswith(b"\r\n"), raw)
        self.assertLessEqual(len(raw), MAX_SENTENCE, raw)
        self.assertTrue(raw.startswith(b"$HC"), raw)
        return self.nmea.parse(raw.decode("ascii").strip(), check=True)

    def test_pynmea2_parses_every_sentence_and_heading_matches_att(self):
        rx = UdpReceiver()
        d = self.daemon(devices=[SIM], extra=["--nmea-udp", "127.0.0.1:%d" % rx.port])
        c = Client(d.socket)
        c.request('?WATCH={"enable":true,"attitude":true};', "WATCH")
        # Wait for a referenced heading (the sim has a magnetometer): HDM appears.
        end = time.monotonic() + 60
        while True:
            raw = rx.sentences(1)[0]
            if kind(raw) == "HDM":
                break
            self.assertLess(time.monotonic(), end, "no HDM within 60 s")
        seen = {}
        for raw in rx.sentences(200):  # 50 reports: 5 s at 10 Hz
            msg = self.check_sentence(raw)
            seen.setdefault(kind(raw), []).append(msg)
        self.assertEqual(set(seen), {"HDG", "HDM", "ROT", "XDR"})  # no HDT: no declination
        att = c.until("ATT", pred=lambda o: o["heading_ref"] == "magnetic")
        hdm = float(seen["HDM"][-1].heading)
        diff = (hdm - att["heading"] + 180) % 360 - 180
        self.assertLess(abs(diff), 2.0, "HDM %s vs ATT %s" % (hdm, att["heading"]))
        hdg = seen["HDG"][-1]
        self.assertAlmostEqual(float(hdg.heading), hdm, delta=2.0)
        self.assertEqual((hdg.deviation, hdg.variation), (None, None))  # unknown: null fields
        self.assertEqual(seen["HDM"][-1].magnetic, "M")
        xdr = seen["XDR"][-1]
        self.assertEqual(xdr.num_transducers, 2)
        names = [(xdr.get_transducer(i).type, xdr.get_transducer(i).units, xdr.get_transducer(i).id) for i in range(2)]
        self.assertEqual(names, [("A", "D", "PTCH"), ("A", "D", "ROLL")])
        for i in range(2):  # the sim lies still and level
            self.assertLess(abs(float(xdr.get_transducer(i).value)), 5.0)
        rot = seen["ROT"][-1]
        self.assertEqual(rot.status, "A")
        self.assertLess(abs(float(rot.rate_of_turn)), 10.0)  # deg/min, at rest
        c.close()
        rx.close()

    def test_ten_per_second_by_default(self):
        rx = UdpReceiver()
        self.daemon(devices=["sim:?rate=200&seed=5&mag=0"], extra=["--nmea-udp", "127.0.0.1:%d" % rx.port])
        rx.sentences(2)
        t0 = time.monotonic()
        got = rx.sentences(2 * 30)  # ROT + XDR per report: 30 reports
        elapsed = time.monotonic() - t0
        self.assertTrue(2.0 < elapsed < 4.5, "30 reports in %.2f s, expected ~3 s" % elapsed)
        self.assertEqual([kind(s) for s in got[:4]], ["ROT", "XDR", "ROT", "XDR"])
        rx.close()

    def test_no_heading_without_a_magnetometer(self):
        rx = UdpReceiver()
        d = self.daemon(devices=["sim:?rate=200&seed=5&mag=0"], extra=["--nmea-udp", "127.0.0.1:%d" % rx.port])
        kinds = set()
        for raw in rx.sentences(100):  # 5 s
            self.check_sentence(raw)
            kinds.add(kind(raw))
        self.assertEqual(kinds, {"ROT", "XDR"})
        s = Client(d.socket)
        out = s.request("?DEVICES;", "DEVICES")["outputs"][0]
        self.assertGreaterEqual(out["heading_omitted"], 50)
        s.close()
        rx.close()

    def test_tcp_listener_config_and_counters(self):
        port = free_port()
        rx = UdpReceiver()
        cfg = ('[nmea]\nudp = ["127.0.0.1:%d"]\ntcp = "127.0.0.1:%d"\ntalker = "HC"\nrate = 5\n'
               'sentences = ["HDM", "XDR"]\n' % (rx.port, port))
        d = self.daemon(config=cfg, devices=[SIM])
        t = socket.create_connection(("127.0.0.1", port), timeout=10)
        t.sendall(b"hello, ignored\r\n")
        buf = b""
        while buf.count(b"\r\n") < 20:
            chunk = t.recv(4096)
            self.assertTrue(chunk, "the listener closed the connection")
            buf += chunk
        for line in buf.split(b"\r\n")[:20]:
            msg = self.check_sentence(line + b"\r\n")
            self.assertIn(msg.sentence_type, ("HDM", "XDR"))
        s = Client(d.socket)
        outs = s.request("?DEVICES;", "DEVICES")["outputs"]
        self.assertEqual([(o["name"], o["target"]) for o in outs],
                         [("nmea", "udp 127.0.0.1:%d, tcp 127.0.0.1:%d" % (rx.port, port))])
        o = outs[0]
        self.assertEqual(o["tcp_clients"], 1)
        self.assertGreater(o["sentences_sent"], 20)
        self.assertGreater(o["sent_bytes"], 20 * 10)
        self.assertEqual(o["dropped"], 0)
        self.assertNotIn("error", o)
        status = d.imuctl("status").stdout
        self.assertIn("output nmea (udp 127.0.0.1:%d, tcp 127.0.0.1:%d)" % (rx.port, port), status)
        self.assertIn("sentences_sent", status)
        t.close()
        wait_until(lambda: s.request("?DEVICES;", "DEVICES")["outputs"][0]["tcp_clients"] == 0,
                   what="the closed TCP client to be gone")
        s.close()
        rx.close()

    def test_unknown_device_sends_nothing_and_says_so(self):
        rx = UdpReceiver()
        cfg = '[nmea]\nudp = ["127.0.0.1:%d"]\ndevice = "no-such-imu"\n' % rx.port
        d = self.daemon(config=cfg, devices=[SIM])
        s = Client(d.socket)
        o = wait_until(lambda: (lambda x: x if x.get("samples_ignored", 0) > 100 else None)(
            s.request("?DEVICES;", "DEVICES")["outputs"][0]), what="ignored samples")
        self.assertIn("device 'no-such-imu' is not publishing", o["error"])
        self.assertEqual(o["sentences_sent"], 0)
        rx.sock.settimeout(0.5)
        with self.assertRaises(socket.timeout):
            rx.sock.recv(4096)
        s.close()
        rx.close()

    def test_bad_settings_stop_the_start_with_the_key(self):
        for extra, config, message in [
            (["--nmea-udp", "no-such-host.invalid:10110"], None, "cannot resolve 'no-such-host.invalid:10110'"),
            (["--nmea-udp", "127.0.0.1"], None, "'127.0.0.1': expected HOST:PORT"),
            ([], '[nmea]\nudp = ["127.0.0.1:99999"]\n', "key 'nmea.udp': '127.0.0.1:99999': port"),
            ([], '[nmea]\nudp = ["127.0.0.1:1"]\ntalker = "x"\n', "key 'nmea.talker'"),
        ]:
            d = self.daemon(devices=[SIM], extra=extra, config=config, start=False)
            d.start(wait=False)
            rc = d.proc.wait(20)
            d.stop()
            self.assertNotEqual(rc, 0, extra)
            self.assertIn(message, d.read_log(), extra)

    def test_reload_keeps_the_running_output_and_says_so(self):
        rx = UdpReceiver()
        d = self.daemon(config='[nmea]\nudp = ["127.0.0.1:%d"]\n' % rx.port, devices=[SIM])
        rx.sentences(2)
        with open(d.config_path, "w") as f:
            f.write('[nmea]\nudp = ["127.0.0.1:%d"]\nrate = 1\n' % rx.port)
        d.send_signal(signal.SIGHUP)
        wait_until(lambda: "[nmea] changes need a restart" in d.read_log(), what="the reload warning")
        t0 = time.monotonic()
        rx.sentences(20)  # at the old 10 Hz: 2 to 4 sentences a report, 20 within 1 s (1 Hz: 5 s)
        self.assertLess(time.monotonic() - t0, 3.0)
        rx.close()

    def test_a_tcp_port_in_use_stops_the_start(self):
        with socket.socket() as busy:
            busy.bind(("127.0.0.1", 0))
            busy.listen(1)
            port = busy.getsockname()[1]
            d = self.daemon(devices=[SIM], config='[nmea]\ntcp = "127.0.0.1:%d"\n' % port, start=False)
            d.start(wait=False)
            self.assertNotEqual(d.proc.wait(20), 0)
            d.stop()
            self.assertIn("nmea output (tcp 127.0.0.1:%d)" % port, d.read_log())
            self.assertIn("Address already in use", d.read_log())


class GpsdReadsNmeaTest(DaemonTest):
    """Debian's gpsd 3.22 on udp://127.0.0.1:PORT, as gpsd(8) documents; gpspipe on its port."""

    def setUp(self):
        super().setUp()
        self.gpsd_bin = need("gpsd", "gpsd")
        self.gpspipe = need("gpspipe", "gpsd-clients")
        self.procs = []

    def tearDown(self):
        for p in self.procs:
            if p.poll() is None:
                p.terminate()
                try:
                    p.wait(10)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()
        super().tearDown()

    def start_gpsd(self, udp_port):
        port = free_port()
        ctl = os.path.join(self.tmp, "gpsd.sock")
        with open(os.path.join(self.tmp, "gpsd.log"), "wb") as log:
            g = subprocess.Popen([self.gpsd_bin, "-N", "-n", "-S", str(port), "-F", ctl,
                                  "udp://127.0.0.1:%d" % udp_port], stdout=log, stderr=subprocess.STDOUT)
        self.procs.append(g)
        wait_until(lambda: g.poll() is not None or self._connects(port), what="gpsd to listen")
        self.assertIsNone(g.poll(), "gpsd exited")
        return port

    def _connects(self, port):
        try:
            socket.create_connection(("127.0.0.1", port), timeout=1).close()
            return True
        except OSError:
            return False

    def pipe_lines(self, args, pred, count, timeout=60):
        """Lines of `gpspipe args` until `count` satisfy pred (returned)."""
        p = subprocess.Popen([self.gpspipe] + args, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
        self.procs.append(p)
        got = []
        end = time.monotonic() + timeout
        os.set_blocking(p.stdout.fileno(), True)
        while len(got) < count:
            self.assertLess(time.monotonic(), end, "gpspipe %s: only %d lines: %s" % (args, len(got), got[-5:]))
            line = p.stdout.readline()
            if not line:
                raise AssertionError("gpspipe %s ended: %s" % (args, got[-5:]))
            if pred(line):
                got.append(line)
        p.terminate()
        p.wait(10)
        p.stdout.close()
        return got

    def test_gpsd_identifies_nmea0183_and_relays_every_sentence(self):
        udp_port = free_port(socket.SOCK_DGRAM)
        port = self.start_gpsd(udp_port)
        self.daemon(devices=[SIM], extra=["--nmea-udp", "127.0.0.1:%d" % udp_port])
        # gpsd's packet layer passes a sentence on only with a valid checksum; it names the
        # driver once it has recognised the stream.
        dev = self.pipe_lines(["-w", "127.0.0.1:%d" % port], lambda l: b'"driver":"NMEA0183"' in l, 1)
        self.assertIn(b"udp://127.0.0.1:%d" % udp_port, dev[0])
        raw = self.pipe_lines(["-r", "127.0.0.1:%d" % port], lambda l: l.startswith(b"$HC"), 200)
        kinds = {l[3:6] for l in raw}
        self.assertEqual(kinds, {b"HDG", b"HDM", b"ROT", b"XDR"}, raw[-5:])
        nmea = need_pynmea2()
        for l in raw:
            nmea.parse(l.decode().strip(), check=True)


if __name__ == "__main__":
    unittest.main()
