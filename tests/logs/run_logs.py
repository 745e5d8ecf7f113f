#!/usr/bin/env python3
"""The regression log suite: feeds each tests/logs/*.log through a real pseudo-terminal into the
real imud and compares what a watching client gets with the log's .chk file.

    IMUD_BIN=build/daemon/imud python3 tests/logs/run_logs.py [--rebuild] [NAME ...]

For each log: start imud (own socket and state directory), watch the raw stream and the DEVICE
events, add the pty as `serial:<link>?<uri keys of the log>`, write the log's bytes into the pty
master in small chunks at a steady pace, obey the directives in the data (README.md), wait
until imud has read and estimated every byte, ask ?DEVICES for the counters, stop imud. The
output is normalized (README.md says what and why) and diffed against NAME.log.chk; --rebuild
writes the .chk files instead. Exit status 0 when every log matched.
"""
import argparse
import concurrent.futures
import difflib
import json
import os
import re
import shutil
import sys
import tempfile
import threading
import time
import tty

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "daemon"))
sys.path.insert(0, HERE)
import imud_harness  # noqa: E402  (the daemon tests' harness: Daemon, Client)

SEPARATOR = b"#=== data ===\n"
DIRECTIVE = re.compile(rb"@@LOG:([A-Z]+)@@\n")
DIRECTIVES = ("PAUSE", "SILENT", "VANISH", "REPLUG")
REQUIRED_KEYS = ("name", "source", "device", "protocol", "uri", "date", "synthetic", "tests")
# Write sizes cycle through these (bytes), one write every PACE_S: reads in imud then end at
# every kind of place inside frames, whatever the log itself does.
CHUNKS = (1, 5, 17, 3, 64, 9, 2, 33, 128, 7, 11, 250)
PACE_S = 0.002
WAIT_S = 10.0  # longest wait for imud to catch up or report a state
WATCH = '?WATCH={"enable":true,"raw":true,"corrected":false,"attitude":false,"bias":false};'


class LogError(Exception):
    pass


def parse_log(path):
    """Returns (header dict, list of (bytes, directive-or-None))."""
    with open(path, "rb") as f:
        data = f.read()
    cut = data.find(SEPARATOR)
    if cut < 0:
        raise LogError("%s: no separator line %r" % (path, SEPARATOR.decode().strip()))
    header, key = {}, None
    for raw in data[:cut].decode("utf-8").splitlines():
        if not raw.startswith("#"):
            raise LogError("%s: header line does not start with '#': %r" % (path, raw))
        text = raw[1:].strip()
        if raw.startswith("#   ") and key:  # continuation of the previous key
            header[key] += " " + text
        elif ":" in text:
            key, value = text.split(":", 1)
            key = key.strip().lower()
            header[key] = value.strip()
    missing = [k for k in REQUIRED_KEYS if k not in header]
    if missing:
        raise LogError("%s: header lacks %s" % (path, ", ".join(missing)))
    stem = os.path.basename(path)[:-len(".log")]
    if header["name"] != stem:
        raise LogError("%s: header name %r is not the file name" % (path, header["name"]))
    if header["synthetic"] not in ("yes", "no"):
        raise LogError("%s: synthetic must be yes or no" % path)
    keys = dict(kv.split("=", 1) for kv in header["uri"].split("&"))
    if keys.get("protocol") != header["protocol"] or not stem.startswith(header["protocol"] + "-"):
        raise LogError("%s: protocol, uri protocol= and file name disagree" % path)
    body = data[cut + len(SEPARATOR):]
    parts, pos = [], 0
    for m in DIRECTIVE.finditer(body):
        name = m.group(1).decode()
        if name not in DIRECTIVES:
            raise LogError("%s: unknown directive %s" % (path, name))
        parts.append((body[pos:m.start()], name))
        pos = m.end()
    parts.append((body[pos:], None))
    return header, parts


def check_generated(path, header):
    """A synthetic log must be exactly what make_logs.py writes for it (no hand edits)."""
    if header["synthetic"] != "yes" or "make_logs.py" not in header["source"]:
        return
    import make_logs  # only needed here; it lives next to this file
    name = header["name"]
    if name not in make_logs.LOGS:
        raise LogError("%s: make_logs.py does not know it" % path)
    with open(path, "rb") as f:
        if f.read() != make_logs.render(name):
            raise LogError("%s differs from what make_logs.py writes (run make_logs.py %s, "
                           "then run_logs.py --rebuild %s)" % (path, name, name))


class Watcher(imud_harness.Client):
    """A harness client that keeps every line it receives, as sent, from a reader thread."""

    def __init__(self, path):
        super().__init__(path)  # reads the VERSION greeting (not recorded: it holds the git rev)
        self.got = []  # (text, object)
        self.cond = threading.Condition()
        self.closed = False
        self.thread = threading.Thread(target=self._run, daemon=True)

    def start(self):
        self.thread.start()

    def _run(self):
        self.sock.settimeout(None)
        try:
            while True:
                chunk = self.sock.recv(1 << 16)
                if not chunk:
                    break
                parts = (self.buf + chunk).split(b"\n")
                self.buf = parts.pop()
                with self.cond:
                    for p in parts:
                        text = p.decode("utf-8")
                        self.got.append((text, json.loads(text)))
                    self.cond.notify_all()
        except OSError:
            pass
        with self.cond:
            self.closed = True
            self.cond.notify_all()

    def mark(self):
        """The number of lines received so far: wait_for(since=mark()) looks only at newer ones."""
        with self.cond:
            return len(self.got)

    def wait_for(self, pred, what, since=0):
        def seen():
            return any(pred(o) for _, o in self.got[since:])

        with self.cond:
            if not self.cond.wait_for(lambda: self.closed or seen(), WAIT_S):
                raise LogError("no %s within %.0f s" % (what, WAIT_S))
            if not seen():
                raise LogError("imud closed the watch before %s" % what)


def raw_request(client, line, cls):
    """Sends a request and returns the reply's text as sent (the harness gives objects)."""
    client.send(line)
    end = time.monotonic() + WAIT_S
    while time.monotonic() < end:
        while not client.lines:
            chunk = client.sock.recv(1 << 20)
            if not chunk:
                raise LogError("imud closed the connection")
            parts = (client.buf + chunk).split(b"\n")
            client.buf = parts.pop()
            client.lines.extend(parts)
        text = client.lines.popleft().decode("utf-8")
        if json.loads(text).get("class") in (cls, "ERROR"):
            return text
    raise LogError("no reply to %s" % line)


class Pty:
    """A pseudo-terminal whose slave is reached through a fixed symlink (the 'device node')."""

    def __init__(self, link):
        self.link = link
        self.master, slave = os.openpty()
        tty.setraw(slave)  # no echo, no CR/LF translation even before imud sets raw mode itself
        target = os.ttyname(slave)
        os.close(slave)
        if os.path.lexists(link):
            os.unlink(link)
        os.symlink(target, link)

    def write(self, data):
        view = memoryview(data)
        while view:
            n = os.write(self.master, view)
            view = view[n:]

    def unplug(self):
        os.unlink(self.link)  # first, so imud's reconnect attempts cannot reach any other pty
        os.close(self.master)
        self.master = -1

    def close(self):
        if self.master >= 0:
            os.close(self.master)
            self.master = -1


class Run:
    """One log through one imud."""

    def __init__(self, path):
        self.path = path
        self.header, self.parts = parse_log(path)
        self.tmp = tempfile.mkdtemp(prefix="imud-logs-")
        os.chmod(self.tmp, 0o755)
        self.link = os.path.join(self.tmp, "ttyIMU")
        self.written = 0
        self.chunk_i = 0
        self.imud_log = ""

    def devices(self):
        return self.control.request("?DEVICES;", "DEVICES")["devices"]

    def wait_until(self, pred, what):
        end = time.monotonic() + WAIT_S
        while time.monotonic() < end:
            devs = self.devices()
            if devs and pred(devs[0]):
                return devs[0]
            time.sleep(0.01)
        raise LogError("%s: not within %.0f s (last: %s)" % (what, WAIT_S, self.devices()))

    def sync_read(self):
        """Waits until imud has read every byte written so far."""
        self.wait_until(lambda d: d["stats"]["bytes"] == self.written,
                        "imud reading all %d bytes" % self.written)

    def sync_all(self):
        """Also waits until the estimator took every sample and the watcher got each one."""
        dev = self.wait_until(lambda d: d["stats"]["bytes"] == self.written and
                              d["samples"] + d["dropped"] == d["stats"]["samples"],
                              "imud reading and estimating all %d bytes" % self.written)
        n = dev["stats"]["samples"]
        if n:
            self.watcher.wait_for(lambda o: o.get("class") == "IMU" and o["seq"] == n - 1,
                                  "IMU seq %d" % (n - 1))

    def wait_state(self, state, since):
        self.watcher.wait_for(lambda o: o.get("class") == "DEVICE" and o.get("state") == state,
                              "DEVICE state %s" % state, since)

    def feed(self, data):
        pos = 0
        while pos < len(data):
            n = CHUNKS[self.chunk_i % len(CHUNKS)]
            self.chunk_i += 1
            self.pty.write(data[pos:pos + n])
            pos += n
            time.sleep(PACE_S)
        self.written += len(data)

    def run(self):
        daemon = imud_harness.Daemon(self.tmp)
        try:
            daemon.start()
            self.control = imud_harness.Client(daemon.socket)
            self.watcher = Watcher(daemon.socket)
            self.watcher.start()
            self.watcher.send(WATCH)
            self.watcher.wait_for(lambda o: o.get("class") == "DEVICES", "WATCH reply")
            self.pty = Pty(self.link)
            uri = "serial:%s?%s" % (self.link, self.header["uri"])
            reply = self.control.request(json.dumps({"uri": uri, "name": "imu0"}).join(
                ["?ADD=", ";"]), "DEVICE")
            if reply.get("class") != "DEVICE":
                raise LogError("ADD refused: %s" % reply)
            self.watcher.wait_for(lambda o: o.get("event") == "add", "DEVICE add event")
            for data, directive in self.parts:
                since = self.watcher.mark()  # a state reached while this part is fed counts
                self.feed(data)
                if directive == "PAUSE":
                    self.sync_read()
                elif directive == "SILENT":
                    self.sync_read()
                    self.wait_state("silent", since)
                elif directive == "VANISH":
                    self.sync_all()
                    self.pty.unplug()
                    self.wait_state("vanished", since)
                elif directive == "REPLUG":
                    self.pty = Pty(self.link)
                    self.wait_state("running", since)
            if self.pty.master >= 0:
                self.sync_all()
            else:
                self.sync_read()
            final = raw_request(self.control, "?DEVICES;", "DEVICES")
            time.sleep(0.05)  # anything the watcher gets late would show up in the diff
            with self.watcher.cond:
                before_stop = len(self.watcher.got)
            rc = daemon.stop()
            if rc != 0:
                raise LogError("imud exited with %s:\n%s" % (rc, daemon.read_log()))
            self.watcher.thread.join(WAIT_S)
            with self.watcher.cond:
                lines = [t for t, _ in self.watcher.got]
            # The ?DEVICES reply where it was asked: before the events of imud's shutdown.
            return self.normalize(lines[:before_stop] + [final] + lines[before_stop:])
        except Exception:
            if daemon.proc is not None:
                daemon.stop()
                self.imud_log = daemon.read_log()
            raise
        finally:
            daemon.stop()
            if getattr(self, "pty", None):
                self.pty.close()
            shutil.rmtree(self.tmp, ignore_errors=True)

    def normalize(self, lines):
        out = []
        last_t = {}
        for text in lines:
            obj = json.loads(text)
            cls = obj.get("class")
            if cls == "IMU":
                dev, t = obj["device"], obj["t_ns"]
                if dev in last_t and t <= last_t[dev]:
                    out.append("# runner: t_ns of %s seq %d does not increase" % (dev, obj["seq"]))
                last_t[dev] = t
                text = re.sub(r',"t_ns":\d+|"t_ns":\d+,', "", text, count=1)
                # The wall clock of the run: present and well-formed, its value left out.
                if not re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{6}Z", obj.get("time", "")):
                    out.append("# runner: no ISO 8601 time in %s seq %d" % (dev, obj["seq"]))
                text = re.sub(r',"time(_tai)?":"[^"]*"', "", text)
            if cls in ("DEVICE", "DEVICES"):
                # From the sample times, which depend on when the reads happened: zero or not.
                text = re.sub(r'"measured_rate":(?!0\.0[,}])[0-9.e+-]+', '"measured_rate":@RATE@', text)
            if cls == "DEVICE" and obj.get("state") == "silent":
                # Sent by a timer: the counters depend on how much had arrived by then.
                text = re.sub(r',"samples":\d+|"samples":\d+,', "", text, count=1)
                text = re.sub(r',"stats":\{[^{}]*\}|"stats":\{[^{}]*\},', "", text, count=1)
            text = text.replace(self.tmp, "@TMP@")
            out.append(text)
        return out


def one_log(name, args, explicit):
    """Runs one log; returns (status, report text). status: ok, fail, bug (left out), wrote."""
    path = os.path.join(HERE, name + ".log")
    chk = path + ".chk"
    rel = os.path.relpath(chk)
    t0 = time.monotonic()
    run = None
    try:
        header, _ = parse_log(path)
        if "known-bug" in header and not (args.known_bugs or explicit):
            return "bug", "bug  %s: left out (known bug: %s)\n" % (name, header["known-bug"])
        if "known-bug" in header and args.rebuild:
            # Its .chk says what imud should do; a rebuild would write the bug into it.
            return "fail", "FAIL %s: not rebuilt (known bug; edit its .chk by hand)\n" % name
        check_generated(path, header)
        run = Run(path)
        got = run.run()
    except Exception as e:  # noqa: BLE001  a crash of one log must not hide the others
        text = "FAIL %s: %s: %s\n" % (name, type(e).__name__, e)
        if run is not None and run.imud_log:
            text += "--- imud's log ---\n%s--- end of imud's log ---\n" % run.imud_log
        return "fail", text
    took = time.monotonic() - t0
    if args.rebuild:
        with open(chk, "w") as f:
            f.write("\n".join(got) + "\n")
        return "wrote", "wrote %s (%d lines, %.1f s)\n" % (rel, len(got), took)
    try:
        with open(chk) as f:
            want = f.read().splitlines()
    except FileNotFoundError:
        return "fail", "FAIL %s: no %s (run with --rebuild)\n" % (name, rel)
    if got == want:
        return "ok", "ok   %s (%d lines, %.1f s)\n" % (name, len(got), took)
    diff = difflib.unified_diff([l + "\n" for l in want], [l + "\n" for l in got],
                                fromfile=rel, tofile="imud output")
    return "fail", "FAIL %s: output differs from %s\n%s" % (name, rel, "".join(diff))


def main():
    ap = argparse.ArgumentParser(description="imud regression logs (tests/logs/README.md)")
    ap.add_argument("--rebuild", action="store_true", help="write the .chk files from this run")
    ap.add_argument("--imud", default=os.environ.get("IMUD_BIN"), help="imud binary ($IMUD_BIN)")
    ap.add_argument("--known-bugs", action="store_true",
                    help="also run the logs whose header has known-bug (they fail until fixed)")
    ap.add_argument("-j", "--jobs", type=int, default=2,
                    help="logs run at the same time, each with its own imud (default 2)")
    ap.add_argument("names", nargs="*", help="logs to run (default: all), e.g. mip-clean")
    args = ap.parse_args()
    if not args.imud:
        ap.error("give --imud or set IMUD_BIN")
    imud_harness.IMUD = args.imud
    names = [n[:-4] if n.endswith(".log") else os.path.basename(n) for n in args.names]
    explicit = bool(names)
    if not names:
        names = sorted(f[:-4] for f in os.listdir(HERE) if f.endswith(".log"))
    start = time.monotonic()
    # Most of a log's time is spent waiting (the write pace, imud's silent timer), so a few
    # logs at once finish sooner even on two cores. Reports are printed in name order.
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        results = list(pool.map(lambda n: one_log(n, args, explicit), names))
    failed, left_out = [], []
    for name, (status, text) in zip(names, results):
        sys.stdout.write(text)
        if status == "fail":
            failed.append(name)
        elif status == "bug":
            left_out.append(name)
    ran = len(names) - len(left_out)
    print("%d logs run, %d failed%s, %d known bugs left out%s, %.1f s" % (
        ran, len(failed), (" (" + " ".join(failed) + ")") if failed else "", len(left_out),
        (" (" + " ".join(left_out) + ")") if left_out else "", time.monotonic() - start))
    return 1 if failed or ran == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
