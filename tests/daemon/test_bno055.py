"""A BNO055 in UART mode on a real pseudo-terminal, played by a register file here: its own
quaternion as the second ATT, and its calibration profile saved and written back at the next
open, in CONFIG mode, before the operating mode."""
import glob
import json
import os
import select
import struct
import threading
import unittest

from imud_harness import Client, DaemonTest, wait_until

CONFIG, AMG, NDOF = 0x00, 0x07, 0x0C
PROFILE = bytes(range(0x40, 0x40 + 22))


class Bno055Uart:
    """The chip's UART protocol (datasheet 4.7) over the master side of a pty: requests
    AA 00 reg len data / AA 01 reg len, answers EE 01 / BB len data. Records every OPR_MODE
    write and every calibration-register write with the mode it arrived in."""

    def __init__(self, link):
        self.master, slave = os.openpty()
        self.slave_name = os.ttyname(slave)
        os.close(slave)
        os.symlink(self.slave_name, link)
        self.regs = bytearray(128)
        self.regs[0:4] = bytes([0xA0, 0xFB, 0x32, 0x0F])
        self.regs[0x3B] = 0x80
        self.regs[0x36] = 0x0F  # ST_RESULT: the power-on self-test passed
        self.lock = threading.Lock()
        self.events = []  # ("mode", m) and ("calib", reg, value, mode)
        self.stop = False
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def set_data(self, acc, quat, calib_stat):
        with self.lock:
            self.regs[0x08:0x0E] = struct.pack("<3h", *(round(a * 100) for a in acc))
            self.regs[0x20:0x28] = struct.pack("<4h", *(round(q * 16384) for q in quat))
            self.regs[0x35] = calib_stat

    def mode_events(self):
        with self.lock:
            return list(self.events)

    def write(self, reg, value):
        mode = self.regs[0x3D]
        if reg == 0x3D:
            self.events.append(("mode", value))
        elif 0x55 <= reg <= 0x6A:
            self.events.append(("calib", reg, value, mode))
            if mode != CONFIG:
                return  # the chip takes them in CONFIG mode only
        self.regs[reg] = value

    def run(self):
        buf = b""
        while not self.stop:
            r, _, _ = select.select([self.master], [], [], 0.05)
            if not r:
                continue
            try:
                buf += os.read(self.master, 512)
            except OSError:
                continue  # no slave open yet
            while True:
                while buf and buf[0] != 0xAA:
                    buf = buf[1:]
                if len(buf) < 4:
                    break
                op, reg, n = buf[1], buf[2], buf[3]
                if op == 0x00:
                    if len(buf) < 4 + n:
                        break
                    with self.lock:
                        for i in range(n):
                            self.write(reg + i, buf[4 + i])
                    buf = buf[4 + n:]
                    out = bytes([0xEE, 0x01])
                else:
                    with self.lock:
                        out = bytes([0xBB, n]) + bytes(self.regs[reg:reg + n])
                    buf = buf[4:]
                os.write(self.master, out)

    def close(self):
        self.stop = True
        self.thread.join()
        os.close(self.master)


class Bno055Test(DaemonTest):
    def chip(self):
        link = os.path.join(self.tmp, "ttyBNO")
        chip = Bno055Uart(link)
        self.addCleanup(chip.close)
        return link, chip

    def test_ndof_sends_the_chips_quaternion_as_a_second_att(self):
        link, chip = self.chip()
        h = 0.5 ** 0.5
        chip.set_data((0.0, 0.0, 9.81), (h, 0.0, 0.0, h), 0x00)
        d = self.daemon(devices=["serial:%s?protocol=bno055&mode=ndof" % link])
        c = Client(d.socket)
        c.request('?WATCH={"enable":true,"raw":false,"corrected":false,"attitude":true};', "WATCH")
        dev_att = c.until("ATT", pred=lambda o: "att_source" in o)
        self.assertEqual(dev_att["att_source"], "device")
        self.assertEqual(dev_att["device"], link)
        self.assertNotIn("self-test", Client(d.socket).request("?DEVICES;", "DEVICES")["devices"][0].get("message", ""))
        self.assertAlmostEqual(dev_att["quat"]["w"], h, places=3)
        self.assertAlmostEqual(dev_att["quat"]["z"], h, places=3)
        self.assertNotIn("heading", dev_att)
        own = c.until("ATT", pred=lambda o: o["seq"] > dev_att["seq"])
        self.assertNotIn("att_source", own)  # imud's own comes first, without the field
        self.assertIn("pitch", own)
        poll = Client(d.socket).request("?POLL;", "POLL")
        self.assertEqual(sorted("att_source" in a for a in poll["att"]), [False, True])
        c.close()
        # imuctl watch shows imud's attitude: no row made of the device's ATT (no pitch there).
        out = d.imuctl("watch", "--csv", "-n", "5", "--streams", "attitude").stdout.splitlines()
        header = out[0].split(",")
        rows = [dict(zip(header, line.split(","))) for line in out[1:]]
        self.assertEqual(len(rows), 5, out)
        self.assertTrue(all(r["pitch_deg"] != "" for r in rows), out)

    def test_the_calibration_profile_is_saved_and_written_back_in_config_mode(self):
        link, chip = self.chip()
        chip.regs[0x55:0x6B] = PROFILE  # what the chip's fusion has calibrated
        chip.set_data((0.0, 0.0, 9.81), (1.0, 0.0, 0.0, 0.0), 0xFF)  # all four levels 3
        d = self.daemon()
        uri = "serial:%s?protocol=bno055&mode=ndof" % link
        d.imuctl("add", uri)
        devices = lambda: Client(d.socket).request("?DEVICES;", "DEVICES")["devices"]
        wait_until(lambda: devices()[0]["stats"].get("profile_reads") == 1, what="the profile read")
        self.assertEqual(devices()[0]["stats"]["calib_mag"], 3)
        d.imuctl("remove", link)
        files = glob.glob(os.path.join(d.state_dir, "*.json"))
        self.assertEqual(len(files), 1, files)
        with open(files[0]) as f:
            saved = json.load(f)
        self.assertEqual(saved["device"], "bno055-calib:" + PROFILE.hex())

        # A power cycle: the chip forgot its calibration.
        with chip.lock:
            chip.regs[0x55:0x6B] = bytes(22)
            chip.regs[0x35] = 0x00
            chip.regs[0x3D] = CONFIG
            chip.events.clear()
        d.imuctl("add", uri)
        wait_until(lambda: devices() and devices()[0]["state"] == "running", what="running")
        ev = chip.mode_events()
        calib = [e for e in ev if e[0] == "calib"]
        self.assertEqual([e[2] for e in calib], list(PROFILE))
        self.assertTrue(all(e[3] == CONFIG for e in calib), calib)
        first_calib = ev.index(calib[0])
        self.assertIn(("mode", CONFIG), ev[:first_calib])
        self.assertIn(("mode", NDOF), ev[first_calib:])
        self.assertEqual(bytes(chip.regs[0x55:0x6B]), PROFILE)


if __name__ == "__main__":
    unittest.main()
