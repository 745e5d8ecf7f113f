"""The hardened imud.service: its systemd-analyze exposure, and imud running under its sandbox.

There is no systemd as PID 1 here, so the unit's restrictions are applied by this file run as a
launcher (`test_unit_hardening.py --sandbox SPEC -- ARGV`), read from the rendered unit itself:
the capability bounding set, NoNewPrivileges, UMask, the SystemCallFilter (expanded with
`systemd-analyze syscall-filter`, loaded with libseccomp), RestrictAddressFamilies (socket()
families), ProtectSystem=strict with the state and runtime directory writable, ProtectHome,
PrivateTmp, ProtectKernelTunables with its ReadWritePaths under /sys, ProtectControlGroups,
ProtectProc/ProcSubset (a proc mount with hidepid=invisible,subset=pid), and the DevicePolicy and
DeviceAllow (a cgroup v1 devices controller, as systemd uses on such hosts). Not applied: the
other seccomp-based ones (RestrictNamespaces, RestrictRealtime, RestrictSUIDSGID,
MemoryDenyWriteExecute, LockPersonality), ProtectKernelModules/Logs, ProtectClock and
ProtectHostname (none of which imud's code path comes near).
"""
import ctypes
import errno
import fnmatch
import glob
import grp
import json
import os
import pwd
import re
import shlex
import shutil
import signal
import socket
import stat
import subprocess
import sys
import time
import unittest

from imud_harness import IMUD, Client, DaemonTest

SOURCE_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
UNIT = os.environ.get("IMUD_UNIT", os.path.join(os.environ.get("IMUD_BUILD_DIR", ""), "udev", "imud.service"))
MAX_EXPOSURE = 4.0
USER, GROUP = "nobody", "nogroup"  # stand-ins for the imud user and group of imud.sysusers
SIM = "sim:?rate=200&seed=3&profile=still"
DEVICES_CGROUP_ROOT = "/sys/fs/cgroup/devices"


def parse_unit(path):
    """{key: [values]} of the [Service] section; an empty assignment resets the list."""
    out, section = {}, None
    with open(path) as f:
        for raw in f:
            line = raw.strip()
            if not line or line[0] in "#;":
                continue
            if line.startswith("["):
                section = line.strip("[]")
                continue
            if section == "Service" and "=" in line:
                k, v = line.split("=", 1)
                if v == "":
                    out[k] = []
                else:
                    out.setdefault(k, []).append(v)
    return out


def devices_of(d):
    c = Client(d.socket)
    try:
        return c.request("?DEVICES;", "DEVICES")["devices"]
    finally:
        c.close()


def syscall_groups():
    """{"@group": [members]} from systemd-analyze syscall-filter (members may be @groups)."""
    text = subprocess.run(["systemd-analyze", "syscall-filter"], capture_output=True, text=True, check=True).stdout
    groups, cur = {}, None
    for line in text.splitlines():
        if line.startswith("@"):
            cur = groups.setdefault(line.strip(), [])
        elif not line.strip() or line.lstrip().startswith("#"):
            if not line.strip():
                cur = None
        elif cur is not None:
            cur.append(line.strip())
    return groups


def expand(item, groups):
    if not item.startswith("@"):
        return {item}
    out = set()
    for m in groups[item]:
        out |= expand(m, groups)
    return out


def allowed_syscalls(filters, groups):
    """systemd's reading of SystemCallFilter= lines: an allow list, then ~ lines taken out of it."""
    allowed = expand("@default", groups)
    for line in filters:
        deny = line.startswith("~")
        names = set()
        for item in line.lstrip("~").split():
            names |= expand(item, groups)
        allowed = allowed - names if deny else allowed | names
    return allowed


def char_majors(pattern):
    """Majors of /proc/devices character drivers whose name matches (systemd's char-NAME)."""
    majors, in_char = [], False
    with open("/proc/devices") as f:
        for line in f:
            if line.startswith("Character"):
                in_char = True
            elif line.startswith("Block"):
                in_char = False
            elif in_char and line.split() and fnmatch.fnmatch(line.split()[1], pattern):
                majors.append(int(line.split()[0]))
    return majors


def device_rules(unit):
    """cgroup v1 devices.allow lines for the unit's DevicePolicy=closed and DeviceAllow=."""
    # What "closed" always allows (null, zero, full, random, urandom, tty, ptmx).
    rules = ["c 1:3 rwm", "c 1:5 rwm", "c 1:7 rwm", "c 1:8 rwm", "c 1:9 rwm", "c 5:0 rwm", "c 5:2 rwm"]
    allow = list(unit.get("DeviceAllow", []))
    if unit.get("ProtectClock") == ["yes"]:
        allow.append("char-rtc r")
    for entry in allow:
        name, perm = (entry.split() + ["rwm"])[:2]
        assert name.startswith("char-"), "only char-NAME classes are emulated: " + entry
        rules += ["c %d:* %s" % (m, perm) for m in char_majors(name[len("char-"):])]
    return rules


# --- the launcher: runs in the child, as root, then execs imud ---------------------------------

MS_RDONLY, MS_NOSUID, MS_NODEV, MS_NOEXEC = 1, 2, 4, 8
MS_REMOUNT, MS_BIND, MS_REC, MS_PRIVATE = 32, 4096, 16384, 1 << 18
CLONE_NEWNS = 0x00020000
PR_CAPBSET_DROP, PR_SET_NO_NEW_PRIVS = 24, 38
libc = ctypes.CDLL(None, use_errno=True)


def check(rc, what):
    if rc != 0:
        err = ctypes.get_errno()
        raise OSError(err, "%s: %s" % (what, os.strerror(err)))


def mount(src, target, fstype, flags, data=None):
    enc = lambda s: s.encode() if s is not None else None
    check(libc.mount(enc(src), enc(target), enc(fstype), ctypes.c_ulong(flags), enc(data)), "mount " + target)


def mount_points():
    """(mount point, per-mount flags worth keeping) from /proc/self/mountinfo, outermost first."""
    out = []
    with open("/proc/self/mountinfo") as f:
        for line in f:
            fields = line.split()
            point = fields[4].encode().decode("unicode_escape")
            opts = fields[5].split(",")
            flags = sum(v for k, v in (("nosuid", MS_NOSUID), ("nodev", MS_NODEV), ("noexec", MS_NOEXEC)) if k in opts)
            out.append((point, flags))
    return out


def under(path, top):
    return path == top or path.startswith(top.rstrip("/") + "/")


def sandbox_filesystem(spec):
    check(libc.unshare(CLONE_NEWNS), "unshare")
    try:
        mount(None, "/", None, MS_REC | MS_PRIVATE)
    except OSError as e:
        if e.errno != errno.EINVAL:
            raise
        # systemd's sandbox needs / to be a mount point, as it is on a booted system, in a VM or
        # a container (docker, systemd-nspawn); a plain chroot's / is a directory.
        raise OSError(e.errno, "/ is not a mount point (a plain chroot?): run the tests in a VM or "
                      "a container, or bind-mount the chroot onto itself first") from None
    writable = list(spec["writable"])
    # PrivateTmp=yes: fresh /tmp and /var/tmp; the test's directory (the state and runtime
    # directories' stand-in) is carried over into the new /tmp.
    keep = [os.open(w, os.O_PATH) for w in writable]
    for t in ("/tmp", "/var/tmp"):
        mount("tmpfs", t, "tmpfs", MS_NOSUID | MS_NODEV, "mode=1777")
    for w, fd in zip(writable, keep):
        os.makedirs(w, exist_ok=True)
        mount("/proc/self/fd/%d" % fd, w, None, MS_BIND)
        os.close(fd)
    # ProtectHome=yes: empty, inaccessible.
    for h in ("/home", "/root", "/run/user"):
        if os.path.isdir(h):
            mount("tmpfs", h, "tmpfs", MS_RDONLY | MS_NOSUID | MS_NODEV | MS_NOEXEC, "mode=000")
    # ProtectKernelTunables=yes keeps ReadWritePaths= under /sys writable.
    sys_rw = [p for p in spec["read_write_paths"] if under(p, "/sys")]
    for p in sys_rw:
        mount(p, p, None, MS_BIND | MS_REC)
    # ProtectSystem=strict (everything but /dev, /proc and /sys), ProtectKernelTunables (/sys),
    # ProtectControlGroups (/sys/fs/cgroup): read-only, except the writable paths above.
    keep_rw = writable + sys_rw + ["/tmp", "/var/tmp"]
    for point, flags in mount_points():
        if any(under(point, k) for k in keep_rw) or under(point, "/dev") or under(point, "/proc"):
            continue
        mount(None, point, None, MS_REMOUNT | MS_BIND | MS_RDONLY | flags)
    # ProtectProc=invisible, ProcSubset=pid.
    options = "hidepid=%s,subset=%s" % (spec["protect_proc"], spec["proc_subset"])
    mount("proc", "/proc", "proc", MS_NOSUID | MS_NODEV | MS_NOEXEC, options)


def sandbox_process(spec):
    import seccomp  # python3-seccomp (Debian), libseccomp's own bindings

    if spec.get("device_cgroup"):  # DevicePolicy=closed, DeviceAllow=
        with open(os.path.join(spec["device_cgroup"], "cgroup.procs"), "w") as f:
            f.write(str(os.getpid()))
    cap_last = int(open("/proc/sys/kernel/cap_last_cap").read())
    sandbox_filesystem(spec)
    os.umask(int(spec["umask"], 8))
    for cap in range(cap_last + 1):
        if cap not in spec["caps"]:
            check(libc.prctl(PR_CAPBSET_DROP, cap, 0, 0, 0), "PR_CAPBSET_DROP %d" % cap)
    if spec["no_new_privs"]:
        check(libc.prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0), "PR_SET_NO_NEW_PRIVS")
    f = seccomp.SyscallFilter(defaction=seccomp.ERRNO(spec["errno"]))
    for name in sorted(set(spec["syscalls"]) - {"socket"}):
        try:
            f.add_rule(seccomp.ALLOW, name)
        except (RuntimeError, ValueError):
            pass  # another architecture's call (arm_fadvise64_64, ...)
    if "socket" in spec["syscalls"]:
        for fam in spec["families"]:
            f.add_rule(seccomp.ALLOW, "socket", seccomp.Arg(0, seccomp.EQ, fam))
    f.load()
    os.execv(spec["argv"][0], spec["argv"])


# --- the tests --------------------------------------------------------------------------------

CAP_NUMBERS = {"CAP_CHOWN": 0, "CAP_DAC_OVERRIDE": 1, "CAP_DAC_READ_SEARCH": 2, "CAP_FOWNER": 3, "CAP_KILL": 5,
               "CAP_SETGID": 6, "CAP_SETUID": 7, "CAP_NET_BIND_SERVICE": 10, "CAP_SYS_ADMIN": 21}


def proc_status(pid):
    with open("/proc/%d/status" % pid) as f:
        return dict(line.rstrip("\n").split(":\t", 1) for line in f if ":\t" in line)


class UnitExposureTest(unittest.TestCase):
    def test_overall_exposure_is_at_most_4(self):
        r = subprocess.run(["systemd-analyze", "security", "--offline=true", "--no-pager",
                            "--threshold=%d" % (MAX_EXPOSURE * 10), UNIT], capture_output=True, text=True)
        m = re.search(r"Overall exposure level for imud.service: ([0-9.]+)", r.stdout)
        self.assertIsNotNone(m, r.stdout + r.stderr)
        print("\nimud.service exposure: %s (at most %.1f)" % (m.group(1), MAX_EXPOSURE), file=sys.stderr)
        self.assertLessEqual(float(m.group(1)), MAX_EXPOSURE, r.stdout)
        self.assertEqual(r.returncode, 0, "systemd-analyze --threshold refused it:\n" + r.stdout + r.stderr)


@unittest.skipUnless(os.geteuid() == 0, "starts imud as root, as systemd does")
class UnitSandboxTest(DaemonTest):
    def setUp(self):
        try:
            import seccomp  # noqa: F401 (the launcher's; checked here for a clear message)
        except ImportError:
            self.fail("python3-seccomp is not installed (tools/install-deps.sh lists it)")
        super().setUp()
        self.unit = parse_unit(UNIT)
        self.cgroup = None

    def tearDown(self):
        super().tearDown()  # stops the daemons first: an occupied cgroup cannot be removed
        if self.cgroup:
            os.rmdir(self.cgroup)

    def config_text(self, d, extra_devices=()):
        """The shipped imud.conf.example, with the test's user, group, paths and devices."""
        with open(os.path.join(SOURCE_DIR, "udev", "imud.conf.example")) as f:
            text = f.read()
        top = 'group = "%s"\nuser = "%s"\nsocket = "%s"\nstate_dir = "%s"\n' % (GROUP, USER, d.socket, d.state_dir)
        text, n = re.subn(r'^group = "imud".*$', top.rstrip("\n"), text, flags=re.M)
        self.assertEqual(n, 1, "imud.conf.example no longer sets group = \"imud\"")
        # [usb] hotplug: libusb's udev monitor, a netlink socket under RestrictAddressFamilies=.
        text, n = re.subn(r"^# \[usb\]\n# hotplug = true", "[usb]\nhotplug = true", text, flags=re.M)
        self.assertEqual(n, 1, "imud.conf.example no longer has a commented [usb] hotplug = true")
        for uri in (SIM,) + tuple(extra_devices):
            text += '\n[[device]]\nuri = "%s"\n' % uri
        return text

    def device_cgroup(self):
        if not os.path.exists(os.path.join(DEVICES_CGROUP_ROOT, "devices.deny")):
            return None
        self.cgroup = os.path.join(DEVICES_CGROUP_ROOT, "imud-unit-test-%d" % os.getpid())
        os.mkdir(self.cgroup)
        with open(os.path.join(self.cgroup, "devices.deny"), "w") as f:
            f.write("a")
        for rule in device_rules(self.unit):
            with open(os.path.join(self.cgroup, "devices.allow"), "w") as f:
                f.write(rule)
        return self.cgroup

    def sandboxed_daemon(self, extra_devices=()):
        """imud with the unit's ExecStart (its config path swapped for the test's) in the sandbox."""
        d = self.daemon(start=False)
        with open(os.path.join(self.tmp, "imud.conf"), "w") as f:
            f.write(self.config_text(d, extra_devices))
        exec_start = shlex.split(self.unit["ExecStart"][0])
        self.assertEqual(os.path.basename(exec_start[0]), "imud")
        i = exec_start.index("--config")
        # A copy in the test's directory, which the sandbox carries over: the build tree may be
        # under /tmp or a home, which PrivateTmp= and ProtectHome= hide.
        binary = os.path.join(self.tmp, "imud")
        shutil.copy2(IMUD, binary)
        argv = [binary] + exec_start[1:i + 1] + [os.path.join(self.tmp, "imud.conf")] + exec_start[i + 2:]
        caps = self.unit["CapabilityBoundingSet"][0].split()
        spec = {
            "argv": argv,
            "caps": [CAP_NUMBERS[c] for c in caps],
            "no_new_privs": self.unit["NoNewPrivileges"] == ["yes"],
            "umask": self.unit["UMask"][0],
            "syscalls": sorted(allowed_syscalls(self.unit["SystemCallFilter"], syscall_groups())),
            "errno": getattr(errno, self.unit["SystemCallErrorNumber"][0]),
            "families": [getattr(socket, f) for f in self.unit["RestrictAddressFamilies"][0].split()],
            "writable": [self.tmp],
            "read_write_paths": self.unit.get("ReadWritePaths", []),
            "protect_proc": self.unit["ProtectProc"][0],
            "proc_subset": self.unit["ProcSubset"][0],
            "device_cgroup": self.device_cgroup() if self.cgroup is None else self.cgroup,
        }
        self.assertEqual(self.unit["ProtectSystem"], ["strict"])
        d.args = [sys.executable, os.path.abspath(__file__), "--sandbox", json.dumps(spec)]
        return d

    def test_imud_runs_drops_root_and_saves_state_under_the_unit_sandbox(self):
        d = self.sandboxed_daemon().start()
        devs = devices_of(d)
        self.assertEqual([v["state"] for v in devs], ["running"], d.read_log())
        self.assertIn("watching USB for IMUs", d.read_log())
        st = proc_status(d.proc.pid)
        nobody = str(pwd.getpwnam(USER).pw_uid)
        self.assertEqual(st["Uid"].split(), [nobody] * 4, st)
        self.assertEqual(int(st["CapEff"], 16), 0, "capabilities left after dropping root")
        wanted = sum(1 << CAP_NUMBERS[c] for c in self.unit["CapabilityBoundingSet"][0].split())
        self.assertEqual(int(st["CapBnd"], 16), wanted)
        self.assertEqual((st["NoNewPrivs"], st["Seccomp"], st["Umask"]), ("1", "2", "0027"))
        sock = os.stat(d.socket)
        self.assertEqual((stat.S_IMODE(sock.st_mode), sock.st_gid), (0o660, grp.getgrnam(GROUP).gr_gid))

        # ExecReload=+/bin/kill: in the sandbox (no CAP_KILL), root may not signal user nobody.
        r = subprocess.run(["setpriv", "--bounding-set=-all,+chown,+setgid,+setuid", "/bin/kill", "-HUP",
                            str(d.proc.pid)], capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0, "a sandboxed kill signalled the dropped daemon")
        d.send_signal(signal.SIGHUP)
        self.wait_log(d, "configuration reloaded")

        self.assertEqual(d.stop(), 0, d.read_log())
        files = glob.glob(os.path.join(d.state_dir, "*.json"))
        self.assertEqual(len(files), 1, os.listdir(d.state_dir))
        for p, mode in ((d.state_dir, 0o750), (files[0], 0o640)):
            s = os.stat(p)
            self.assertEqual((stat.S_IMODE(s.st_mode), str(s.st_uid)), (mode, nobody), p)
        with open(files[0]) as f:
            self.assertEqual(json.load(f)["format"], "imud-estimator-state")

        # The next start: systemd gives StateDirectory= back to root first; root, without
        # CAP_DAC_OVERRIDE, then reads the saved state before dropping again.
        for p in [d.state_dir] + files:
            os.chown(p, 0, 0)
        d2 = self.sandboxed_daemon().start()
        devs = devices_of(d2)
        self.assertTrue(devs[0]["restored"], d2.read_log())
        self.assertEqual(d2.stop(), 0, d2.read_log())

    def test_device_outside_the_device_allow_list_is_refused_and_reported(self):
        if not os.path.exists(os.path.join(DEVICES_CGROUP_ROOT, "devices.deny")):
            self.skipTest("no cgroup v1 devices controller to apply DevicePolicy= with")
        master, slave = os.openpty()  # /dev/pts/N: char-pts is not in DeviceAllow=
        self.addCleanup(os.close, master)
        self.addCleanup(os.close, slave)
        pty = os.ttyname(slave)
        d = self.sandboxed_daemon(extra_devices=["serial:%s?protocol=text" % pty]).start()
        devs = devices_of(d)
        self.assertEqual([v["state"] for v in devs], ["running"], d.read_log())
        self.assertRegex(d.read_log(), r"device serial:%s.*Operation not permitted" % re.escape(pty))
        self.assertEqual(d.stop(), 0, d.read_log())

    def wait_log(self, d, text, timeout=10.0):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if text in d.read_log():
                return
            time.sleep(0.05)
        self.fail("no %r in the log:\n%s" % (text, d.read_log()))


if __name__ == "__main__":
    if len(sys.argv) >= 3 and sys.argv[1] == "--sandbox":
        sandbox_process(json.loads(sys.argv[2]))
    else:
        unittest.main()
