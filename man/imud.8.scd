imud(8) "imud" "System Manager's Manual"

# NAME

imud - IMU daemon with gyroscope bias compensation, serving local clients

# SYNOPSIS

*imud* [*-F*] [*-c* _FILE_] [*-s* _SOCKET_] [*--state-dir* _DIR_] [*-d* _URI_]...
\[*-p* _NAME_=_VALUE_]... [*-u* _USER_] [*--no-state*]

*imud* *--help* | *--version*

# DESCRIPTION

*imud* reads inertial measurement units (accelerometer, gyroscope and, where
present, magnetometer), removes the gyroscope bias with an estimator that runs
inside the daemon, estimates the attitude, and serves the results to local
clients over a Unix socket. It is to IMUs what *gpsd*(8) is to GPS receivers:
clients speak JSON lines with gpsd conventions (*?WATCH*, *?POLL*, ...), see
*imud-protocol*(7). *imuctl*(1) is its client.

Each device is named by a device URI (see *DEVICE URIS*). It is opened at
start from the configuration file *imud.conf*(5) or the command line, or later
with *imuctl add*. One estimator runs per device; its state (the learned bias
and its uncertainty, the magnetic reference) is saved to the state directory
and restored when the same device is opened again, so a restart does not have
to learn the bias anew.

## The path of a sample

. The device's thread reads a sample from the hardware or the file, converts it
  to SI units (m/s^2, rad/s, uT, degC) and stamps it with CLOCK_MONOTONIC in ns.
. It pushes the sample into the one bounded queue that all devices share
  (*queue_capacity* samples). A device thread never waits for the estimator:
  when the queue is full the oldest sample is dropped and counted in the
  device's *dropped* counter. Only *replay:* at *speed=max* waits instead.
. The estimator thread takes every queued sample in one batch and runs each
  through its device's estimator. A sample with NaN or saturated values is
  refused (counter *rejected*). The result is the bias-corrected rate, the
  bias with its 1-sigma, the attitude (quaternion, roll, pitch, heading) and
  the rest and magnetic-disturbance flags.
. The socket server encodes each watched stream of the sample once and queues
  the lines to every client that watches it. Each client has its own bounded
  output buffer (*client_buffer_kib*): a client that does not read fast
  enough loses whole samples, never part of a line, and is told how many with
  an *OVERFLOW* object. Other clients and the devices are not slowed down.

## Threads

One thread per device (reading only), one estimator thread (every estimator;
it takes the whole queue at once, in batches), one socket thread (epoll: accepting,
requests, flushing), and the main thread (signals, periodic state saves,
the systemd watchdog, configuration reload). With capture on (*--capture*,
*[capture]*), one writer thread writes the raw samples the estimator thread
queues for it.

# OPTIONS

*-c*, *--config* _FILE_
	The configuration file (TOML, see *imud.conf*(5)). Default
	_/etc/imud/imud.conf_. A missing default file is not an error (imud then
	runs with the built-in defaults and the command line); a file given with
	*--config* must exist. *--config ""* reads no file at all: the command
	line alone (tests, demos). A directory, FIFO or device node given as the
	file (or found at the default path) is refused: imud exits saying so.

*--capture* _DIR_
	Record every raw sample of every device to rotating CSV files in _DIR_
	(the flight recorder; relative to the working directory), one folder per
	device: _DIR_/_NAME_/_NAME_-_YYYYmmddTHHMMSS_-_NNNN_.csv. Replaces the
	*dir* of the *[capture]* table (*imud.conf*(5)), whose other keys (size
	and number of files, which devices) apply, else their defaults. Started,
	stopped and shown at run time with *imuctl capture*. A folder that cannot
	be created or written is logged and imud runs without capture.

*-F*, *--foreground*
	Stay in the foreground. *imud* never forks and always logs to standard
	error; the flag is accepted so that gpsd-like scripts work unchanged.

*-s*, *--socket* _PATH_
	The socket to listen on, overriding *socket* of the configuration.
	Default: _/run/imud/imud.sock_ when started as root, else
	_$XDG_RUNTIME_DIR/imud/imud.sock_ (or _/tmp/imud-UID/imud.sock_ without
	XDG_RUNTIME_DIR). *IMUD_SOCKET* in the environment overrides the default
	but not this option. A missing parent directory is created. A stale
	socket (nobody listening) is replaced; if another *imud* answers on the
	path, *imud* exits with an error.

*--state-dir* _DIR_
	Where estimator state is saved, overriding *state_dir* of the
	configuration. Default: _/var/lib/imud_ as root, else
	_$XDG_STATE_HOME/imud_ (or _~/.local/state/imud_). Created with mode 0750
	when missing. If it cannot be created imud warns and runs without
	saving.

*-d*, *--device* _URI_
	Open this device (repeatable). When given, the *[[device]]* tables of the
	configuration are ignored, also on reload. See *DEVICE URIS*.

*-p*, *--param* _NAME_=_VALUE_
	An estimator parameter for every device, in SI units (repeatable). It
	overrides the *[estimator]* table of the configuration; a device's own
	*[device.estimator]* table still wins. Names, units and ranges are listed
	in *imud.conf*(5) and by *imuctl process --list-params*. An unknown name or
	a value out of range is an error at start.

*-u*, *--user* _USER_
	When started as root, the user to become once the socket and the devices
	are open, overriding *user* of the configuration (default _imud_). An
	empty string ("") keeps root. Ignored when not started as root. The user
	must exist: the installed sysusers.d entry creates _imud_ at boot or with
	*systemd-sysusers*; run from a build tree, either keep root with *--user ""*
	or create it with *systemd-sysusers udev/imud.sysusers*.

*--no-state*
	Neither restore nor save estimator state: every device starts with a
	fresh estimator.

*--gpsd-listen* _HOST:PORT_
	Serve gpsd's protocol on this TCP address, read-only, as the *[gpsd]*
	table of *imud.conf*(5) does: e.g. 127.0.0.1:2947, or an IPv6 address in
	brackets. Repeatable; added to the table's *listen*.

*--nmea-udp* _HOST:PORT_
	Send NMEA 0183 sentences (HDG, HDM, ROT, XDR) to this UDP address, as
	the *[nmea]* table of *imud.conf*(5) does. Repeatable; added to the
	table's *udp*. A host that does not resolve stops the start.

*--mqtt* _URL_
	Publish to the MQTT broker at _URL_ (mqtt://_HOST_[:_PORT_] or
	mqtts://...), replacing the *url* of the *[mqtt]* table of
	*imud.conf*(5); the table's other keys still apply.

*-h*, *--help*
	Print the options, with the device URI schemes of this build, and exit.

*--version*
	Print the version and exit.

# OUTPUTS

Besides its socket, imud feeds every published sample to the outputs its
configuration asks for; each only queues on the estimator thread and does its
I/O on a thread of its own, so none can slow a device or another output.
*?DEVICES* and *imuctl status* show each with its counters and last error.

*NMEA 0183* (*[nmea]* in *imud.conf*(5), *--nmea-udp*): at *rate* (10 Hz),
HDG and HDM (magnetic heading, only while the magnetometer references it),
ROT (deg/min, positive to starboard) and XDR (pitch PTCH and roll ROLL in
degrees), talker HC, as UDP datagrams (broadcast allowed) and to the clients
of a TCP listener; a TCP client that falls 64 KiB behind is dropped, the others
lose nothing. HDT waits for the declination, which imud does not know yet.
Counters: *sentences_sent*, *sent_bytes*, *dropped*, *send_errors*,
*tcp_clients*, *tcp_clients_dropped*, *heading_omitted*.

*MQTT* (*[mqtt]* in *imud.conf*(5), *--mqtt*): ATT, BIAS and IMU objects at
their rates on _prefix_/_id_/att, /bias and /imu, the retained DEVICE object on
_prefix_/_id_/device, _prefix_/status online or offline (retained, also the
will) and, with *homeassistant*, Home Assistant discovery configs. The broker
may be down at start or go away: imud keeps running, reconnects with a backoff
from 1 s to 30 s and counts what it drops (*dropped*, *connects*,
*disconnects*). A refused login is logged once and shown as the error, e.g.
"broker 127.0.0.1:1883: not authorised".

*gpsd clients* (*[gpsd]* in *imud.conf*(5), *--gpsd-listen*): a read-only TCP
listener speaking gpsd's protocol (VERSION with proto_major 3, gpsd's WATCH,
DEVICES and POLL, CR LF line ends), so that *gpspipe*, python3-gps and other
gpsd clients read ATT objects: pitch, roll, acceleration, angular rate,
magnetic field and temperature in gpsd's units. gpsd's *heading* is from true
north and waits for the declination; the magnetic heading goes as *mheading*
while the magnetometer references it. Counters: *clients*, *watching*,
*lines_sent*, *dropped*, *bad_requests*, *denied*.

# SIGNALS

*SIGTERM*, *SIGINT*
	Stop: close the devices, save every estimator state, close the clients,
	remove the socket (unless it came from socket activation) and exit 0.

*SIGHUP*
	Reload the configuration file, with the same command line applied on
	top. If the new file is bad (a syntax error, an unknown key, a value out
	of range), the error is logged and the running configuration is kept
	unchanged; so it is when the file has become a directory or anything
	but a regular file. Otherwise the new *[estimator]* defaults apply to devices opened
	from then on, devices whose URI is no longer configured are closed (their
	state is saved), and newly configured URIs are opened. Devices whose URI
	stays keep running with their estimator as it is. See *imud.conf*(5),
	*RELOAD*, for what needs a restart.

*SIGPIPE* is ignored: a client that goes away is just closed.

# FILES

_/etc/imud/imud.conf_
	The configuration, see *imud.conf*(5).

_/usr/lib/udev/rules.d/60-imud.rules_, _/usr/lib/systemd/system/imud-device@.service_
	Hotplug, see HOTPLUG.

_/usr/lib/udev/rules.d/61-imud-hidraw.rules_
	Gives the hidraw nodes of the USB IMUs imud knows (listed by
	*imuctl devices --known*) to group imud, so that imud can open them
	after dropping root.

_/run/imud/imud.sock_
	The socket (when run as root or by systemd). Mode 0660; its group is the
	configuration's *group*. Members of that group, root and imud's own user
	may send the requests that change the daemon (*?SET*, *?RESET*, *?ADD*,
	*?REMOVE*, *?SELFTEST*); everyone who can open the socket may read.

_DIR_/_NAME_/_NAME_-_YYYYmmddTHHMMSS_-_NNNN_.csv
	The capture files of device _NAME_ (*--capture*, *[capture]*; characters
	of the name other than letters, digits, *-*, *\_* and *.* become *\_*): the
	UTC time the file was opened and a counter that goes on from the files
	already there, so the names sort in time order. The columns of *imuctl
	record* plus *seq*, the sample's own sequence number (a gap is a sample
	the daemon lost before capture), before *time*. Plain CSV; with *compress =
	"gzip"* a full file is compressed once closed, to the same name plus
	_.gz_. Each write is whole rows; the open file is written every
	100 ms and synced every second, a full one synced and closed. After a
	SIGKILL every file is complete; after a power cut the open one may end in
	a torn line, which *replay:* and *imuctl* skip.

_/var/lib/imud/<id>.json_
	The saved estimator state of the device with stable id _<id>_ (the
	characters of the id other than letters, digits, *-*, *\_* and *.* are
	replaced by *\_*, e.g. _sim-1.json_). A JSON object with *format*
	("imud-estimator-state"), *version* (1), *stable_id*, *method* and
	*estimator*, and *device* where the device has a state of its own (the
	BNO055's calibration profile, "bno055-calib:" and 44 hex digits), given
	back to the device before it opens, and *calibration* where one was
	stored by *imuctl calibrate* (a versioned object, *imud-protocol*(7),
	?CALIBRATION; written at once, with the same atomic write). Written every *save_interval_s* seconds, when a device is
	removed and at stop, atomically (temporary file, fsync, rename), so a
	crash leaves the old or the new file. A corrupt or foreign file, one that
	cannot be read (permissions), a directory, FIFO or device node in its
	place, or a file over 1 MiB is ignored, logged, and reported in the
	device's *warning* (kept until the device is removed); it never stops or
	blocks the daemon. A file that could not be read at all is not
	overwritten either. Delete the file (or send *?RESET*) to make the
	estimator start over.

# SYSTEMD

*imud.service* runs *imud --foreground --config /etc/imud/imud.conf* with
*Type=notify*:

- *READY=1* once the socket listens and the configured devices are open,
  with *STATUS=* "N/M devices running, K clients" and *MAINPID=*.
- *STATUS=* is refreshed at every state save; *RELOADING=1* and then
  *READY=1* bracket a reload (*systemctl reload imud* sends SIGHUP);
  *STOPPING=1* at stop.
- *WATCHDOG=1* is sent at least every third of *WatchdogSec=* (10 s in the
  shipped unit) from the main loop, so a hung daemon is restarted.

*Socket activation*: *imud.socket* listens on _/run/imud/imud.sock_ (mode
0660, group imud) and hands it to imud as file descriptor 3; imud adopts it
and never unlinks it. Exactly one listening Unix stream socket must be
passed, anything else is an error at start.

*Dropping root*: the service starts as root so it can open device nodes; after
the socket and the devices are open imud hands the state directory to the
user *imud* (created by the shipped sysusers.d entry, member of dialout, i2c
and plugdev) and becomes that user with its groups. It refuses to run on if it
could regain root. Devices added later (hotplug, *imuctl add*) must therefore
be readable by user imud.

Logging goes to standard error; under systemd (JOURNAL_STREAM set) each line
carries its syslog priority (<3> error, <4> warning, <6> info), otherwise it
starts with "imud: ".

# SECURITY

*imud.service* runs imud in a systemd sandbox: until it drops root it keeps only
CAP_CHOWN, CAP_SETGID and CAP_SETUID; it may open only the device classes its
backends use (*DeviceAllow=*); the file system is read-only but for
_/var/lib/imud_ and _/run/imud_, and _/home_, _/root_ and _/tmp_ are hidden (keep
replay logs elsewhere). _docs/security.md_ in the source lists every directive,
what is left open and the *systemd-analyze security* exposure (2.4); widen it
with a drop-in (*systemctl edit imud*).

# HOTPLUG

The udev rules _/usr/lib/udev/rules.d/60-imud.rules_ match IMUs by their USB
vendor and product ID and hand them to the daemon, the way gpsd's
*gpsdctl@.service* does: a match sets the udev property *IMUD_URI* (the
device URI, with *$devnode* for the node), tags the device for systemd and
adds *imud-device@%k.service* to *SYSTEMD_WANTS*. That unit is bound to the
device (*BindsTo=dev-%i.device*); starting it runs *imuctl hotplug add
/dev/%I*, which sends *?ADD* with that URI; unplugging stops it, which runs
*imuctl hotplug remove /dev/%I* (*?REMOVE*, the estimator state is saved).
Socket activation starts imud on the first plug if it is not running.

The shipped list holds only IDs that belong to an IMU maker (MicroStrain
199b:3065, MIP over CDC-ACM). Generic USB-serial bridges (CP210x, FTDI,
PL2303, CH340, ...) sit in front of many IMUs and many other things, so they
are never claimed; list your own in a drop-in, e.g.
_/etc/udev/rules.d/61-imud-local.rules_:

```
SUBSYSTEM=="tty", ATTRS{idVendor}=="10c4", ATTRS{idProduct}=="ea60", \
  ATTRS{serial}=="0001", ENV{IMUD_NAME}="witmotion", \
  ENV{IMUD_URI}="serial:$devnode?protocol=witmotion&baud=115200", \
  TAG+="systemd", ENV{SYSTEMD_WANTS}+="imud-device@%k.service"
```

then *udevadm control --reload* and replug. *udevadm info /dev/ttyUSB0*
shows whether *IMUD_URI* was set; *systemctl status imud-device@ttyUSB0*
shows what the add step printed. A device that vanishes without udev (a
reset, a cable fault) is handled by the daemon itself: it reports *vanished*,
keeps its state and reopens it when the node returns.

*imud's own USB hotplug*: with *hotplug = true* in the *[usb]* table of
*imud.conf*(5), imud watches USB itself (libusb hotplug; Debian's libusb
takes its events from systemd-udevd, which must run: imud warns at start
when it finds no _/run/udev/control_). A device that is
plugged in, or is attached when imud starts, is opened when it is an IMU
imud can read without being told the protocol: a HID Sensors hub (as
*hid:*_VID_*:*_PID_*:*_serial_, or as *iio:*_HID device_ when the kernel's
hid-sensor-hub serves it), a HID vendor profile (*imuctl devices --known*),
or one of the *[usb]* *ids* with such reports. imud waits until the
device's nodes have stopped changing (the kernel binds hid-generic or
hid-sensor-hub first) and retries a failed open for 15 s. When the device
leaves, imud closes it (DEVICE *remove*; the state is saved under the USB
serial number and restored at the next plug). Serial devices are left to the
udev rules above, which name their protocol, and a device already open
(configured, or added by udev) is not opened twice. imud opens these devices
as its *user*: _61-imud-hidraw.rules_ gives the hidraw nodes of the known
VID:PIDs to group imud; give other nodes the same group in a drop-in, e.g.
*SUBSYSTEM=="hidraw", ATTRS{idVendor}=="1209", ATTRS{idProduct}=="0001",
GROUP="imud", MODE="0660"*.

# DEVICE URIS

	_scheme_*:*[_path_][*?*_key_*=*_value_[*&*_key_*=*_value_]...]

The scheme ends at the first colon, so a path may contain colons. *%XX* is
decoded in the path, keys and values (*%3F* = ?, *%26* = &, *%3D* = =, *%25*
= %). Numbers use a decimal point (*1e3* works, *nan* and *inf* do not),
integers may be hex (*0x68*), booleans are *1*/*0*, *true*/*false*,
*yes*/*no*, *on*/*off*. Every backend refuses keys it does not know. Errors
begin with "bad device URI '<uri>': " and name the part that is wrong. The
device's name, as clients see it, is the *name* from the configuration or
*imuctl add -n*, else the URI's path (_/dev/ttyUSB0_, the replay file), else
the scheme numbered from 0 (*sim0*, *sim1*, ...). A name already taken gets
"#2", "#3", ... appended (a name ending in 0 counts up instead). The schemes of a build are listed by *imud --help*. The full
description of each backend (every key, its range, the controls and the
counters) is in _docs/devices.md_ of the source.

Every scheme also takes *mount=* and *mag_mount=*: the rotation from the
sensor's (or the magnetometer's) axes to the body frame (x right, y forward, z
up), a preset such as *rot-z-90* or *upside-down*, or nine numbers
_r11_,_r12_,...,_r33_ (row-major). It is applied to every sample before the
estimator, after the backend's own alignment (an *iio:* mount_matrix). A
matrix that is not a rotation is an error naming the device and the matrix;
imud then does not start. The presets and the frame are in *imud.conf*(5).

*sim:*[*?*_key_*=*_value_...]
	A deterministic simulated 9-axis MEMS IMU with ground truth: the same
	seed and options give the same samples. Keys (default): *rate* (1000 Hz,
	1-8000), *batch_ms* (10 ms, 1-1000: the due samples are emitted together
	that often, as a FIFO read at a watermark; 1 = each within about 1 ms of
	its time), *seed* (1; the stable id is sim-_seed_), *profile* (*mixed*;
	*still*, *turns*, *mixed*, *motion*; *faces*: each face up in turn, held
	*face_time* (5 s); *poses*: the faces, then six cube corners; *tumble*:
	every direction; the last three for calibration tests),
	*bias* (0.3,-0.2,0.5 deg/s),
	*bias_tc* (0.02,-0.015,0.01 deg/s/degC), *bias_instability* (0.003 deg/s),
	*bias_tau* (100 s), *gyro_noise* (0.01 deg/s/sqrt(Hz)), *accel_noise* (300
	ug/sqrt(Hz)), *mag* (1), *mag_rate* (100 Hz), *mag_noise* (0.3 uT),
	*disturbance* (0), *field* (48 uT), *dip* (60 deg), *temp* (25 degC),
	*temp_rise* (8 degC), *temp_slope* (0.01 degC/s), the true calibration
	errors *accel_bias* (0.02,-0.03,0.04 m/s2), *accel_scale* (1,1,1),
	*accel_cross* (0,0,0), *mag_hard* (0,0,0 uT), *mag_scale* (1,1,1)
	(docs/devices.md). Controls:
	*sampling_frequency*, *profile*, *mag_disturbance*.

*replay:*_file_[*?speed=*_1_|_N_|*max*[*&loop=*_0_|_1_]]
	Play back an IMU log as written by *imuctl record* or the capture
	(*--capture*; a name ending in _.gz_ is read through zlib), or a folder of one device's capture files (_DIR_/_NAME_),
	played in name order (their time order) as one stream: a file whose
	times start before the previous one's end (a reboot between them) is
	shifted to follow it one sample period later (columns *t_s*,
	*gyr\_{x,y,z}\_rad\_s*, *acc\_{x,y,z}\_m\_s2*, optionally *mag\_{x,y,z}\_uT* and
	*temp_c*; the Fusion example CSV is read too). *speed=1* is real time,
	_N_ is N times faster, *max* as fast as the estimator takes the samples
	without ever dropping one (the estimates then equal *imuctl process* on
	the same file). *loop=1* starts over at the end. Malformed lines are
	skipped and counted (*lines_bad*); so is a torn last line, the final line
	without its newline that does not parse (a writer cut off by a crash or
	a power cut), and the rest of the file plays. The path is relative to imud's working
	directory. The stable id is replay-_absolute path_.

*serial:*_node_*?protocol=*_P_[*&baud=*_B_][*&*_key_*=*_value_...]
	A serial IMU on a tty (USB-serial adapter, CDC-ACM, UART, pseudo-terminal),
	opened raw 8N1 and exclusively (TIOCEXCL). _P_ is *vectornav* (ASCII
	$VNYMR/$VNIMU, XOR or CRC-16 checksum), *witmotion* (11-byte 0x55 frames),
	*mip* (MicroStrain MIP, Fletcher-16) or *text* (one line of numbers per
	sample; *columns=*, *gyro=*, *acc=*, *mag=* give order and units). Keys
	(default): *baud* (115200), *rate* (0: learned from the arrivals),
	*silent_after* (5 s without a valid frame: state *silent*, "wrong baud rate
	or protocol?"), *reconnect* (1 s: retry period after the node vanished).
	A node that goes away is reported *vanished*, its estimator state saved,
	and reopened when it returns. Counters: *bytes*, *samples*, *frames_ok*,
	*frames_bad_checksum*, *frames_bad_length*, *frames_bad_value*,
	*frames_ignored*, *garbage_bytes*, *reconnects*. After a reconnect the
	unfinished frame of the old connection is discarded (counted as garbage).
	The stable id is usb-_serial_-_protocol_ where the USB device has a serial
	number, else serial-_node_-_protocol_.
	With *protocol=bno055* the tty is a Bosch BNO055 in its UART mode (PS1
	high): not a stream but the chip's register protocol (request *AA*, answer
	*BB*/*EE*), polled at *rate* (100 Hz) by the same chip core as *chip=bno055*
	on I2C; keys *baud* (115200), *rate*, *reconnect*, *mode*. Counters and
	controls are those of the I2C chip, plus *uart_retries* (BUS_OVER_RUN
	answers asked again) and *uart_garbage_bytes*. Recommended on a Raspberry Pi, whose
	I2C controller mishandles the BNO055's clock stretching.

*i2c:*_/dev/i2c-N_*?chip=*_C_[*&addr=*_A_][*&drdy=*_gpiochipN:LINE_[*&edge=*_E_]][*&*_key_*=*_value_...]
	A chip on the host's I2C bus through i2c-dev. _C_ is a row of the chip
	table: *mpu6050*, *mpu6500*, *mpu9250* (with its AK8963), *icm20948* (with
	its AK09916), *lsm9ds1* (accel/gyro and magnetometer at two addresses),
	*icm42688*, *icm42605* (0x68/0x69), *lsm6dso*, *lsm6dsox*, *ism330dhcx*
	(0x6a/0x6b), *bno055* (0x28/0x29; *mode=amg* raw sensors, *mode=ndof* also
	the chip's own quaternion as a second *ATT* with *att_source* "device";
	counters *calib_sys*, *calib_gyr*, *calib_acc*, *calib_mag* 0..3; the
	calibration profile, read when all four reach 3, is saved with the
	device's state and written back, in CONFIG mode, at the next open).
	Transfers are combined I2C_RDWR messages where the adapter can, SMBus
	I2C-block reads of at most 32 bytes where it only does SMBus (i2c-stub is
	one). *addr* is the 7-bit address (the chip's default). *drdy* names a GPIO
	line (libgpiod) whose *edge* (*rising*, *falling*, *both*) marks a new
	sample: the kernel's event time becomes the sample time, and a read that
	finds more than one sample per edge counts *missed_interrupts*. Without it
	the chip is polled at *rate* (its output data rate). Chip keys: *fifo*
	(1: read the FIFO in bursts; 0: the data registers once per edge), *mag*
	(MPU-6050 on a GY-87 board: *qmc5883l*, *hmc5883l* or *none*, reached
	through the I2C bypass; ICM-42688-P and the LSM6DSO family: a
	magnetometer on the same bus, *lis3mdl* (0x1e), *lis3mdl_1c*, *lis2mdl*,
	*mmc5983ma*, or any of the above), *mag_bus* (LSM6DSO family: *host*, the
	default, for a magnetometer on the host's bus; *shub* for one wired to the
	chip's own SDx/SCx pins, reached through its sensor hub: *lis2mdl*,
	*lis3mdl*, *lis3mdl_1c* only; it works on SPI too, runs only while the
	accelerometer does, and a magnetometer that does not answer there is a
	probe error), *shub_pullup* (1: the hub's internal pull-ups on SDx/SCx,
	for boards without their own; only with *mag_bus=shub*), *ag_addr*,
	*mag_addr* (LSM9DS1),
	*self_test* (ICM-42688-P/ICM-42605 and the LSM6DSO family: 1 runs the
	chip's self-test at the probe; keep the board still; a failure is an
	error). The chip is
	identified by WHO_AM_I (a wrong chip is an error naming what was found),
	reset and configured; controls *odr*, *accel_range*, *gyro_range*, *dlpf*
	(not on the LSM6DSO family; *mag_range*, *mag_odr* on the LSM9DS1; *aaf*,
	the anti-alias filter, on the ICM-42688-P) change it live. *reconnect*
	(1 s): a bus error marks the device *vanished*; it is reopened and probed
	again. Counters: *samples*, *reads*, *bus_errors*, *missed_interrupts*,
	*fifo_overflows*, *reconnects*, *drdy_clock_mismatch* and the chip's own.

*spi:*_/dev/spidevB.C_*?chip=*_C_[*&speed=*_HZ_][*&mode=*_0-3_][*&aux=*_node_][*&drdy=*...]
	The same chips on SPI through spidev: full-duplex SPI_IOC_MESSAGE
	transfers with the chip's read flag, *speed* (1 MHz) and *mode* (0) set
	and read back. The MPU-9250 and ICM-20948 reach their magnetometers
	through their own I2C master; the LSM9DS1's magnetometer is a second chip
	select given by *aux*. Keys otherwise as *i2c:*. Details: _docs/bus.md_,
	_docs/chips.md_.

*iio:*[_name_|*iio:device*_N_][*?*_key_*=*_value_...]
	A Linux IIO device (a kernel driver such as inv-mpu6050, bmi160,
	st_lsm6dsx, or hid-sensor-hub's accel_3d/gyro_3d/magn_3d). IIO devices
	that share a parent are one IMU. Buffered capture: the scan elements are
	enabled, *current_timestamp_clock* set to monotonic, the trigger, buffer
	length and watermark set, each element decoded from its *\_type*
	(endianness, sign, bits, storage, shift) and scaled with *\_scale*,
	*\_offset* and the mount matrix; the timestamp channel is the sample time.
	Keys: *trigger*, *buffer* (1, or 0 to poll *\_raw* at *rate*), *length*,
	*watermark*, *rate* (written to *sampling_frequency*), *reconnect*,
	*silent_after*, *sysfs* and *dev* (roots, for tests). Everything changed is
	put back at stop; a buffer another reader holds (EBUSY) is a clear error.
	Details: _docs/iio.md_.

*hid:*_vid_*:*_pid_[*:*_serial_][*?*_key_*=*_value_...]
	A USB HID IMU through hidapi (hidraw). A HID Sensors device (usage page
	0x20: accelerometer, gyrometer, compass) is decoded from its report
	descriptor, read from sysfs; its report interval is set with *rate*. A
	device with vendor-defined reports is read through a profile (*profile=*:
	*dualsense*, *dualsense-edge*, *dualshock4*, *dualshock4-v2*; *auto* picks by
	VID:PID); devices without a magnetometer run the estimator without one.
	When the kernel's hid-sensor-hub already serves the device as IIO, *hid:*
	refuses and names the *iio:* device to use instead (*force=1* overrides),
	so one device is listed once. Keys: *profile*, *rate*, *force*,
	*reconnect*, *silent_after*, *sysfs*. The stable id is usb-_serial_-hid.
	*imuctl devices --scan* lists the USB devices imud knows, with their nodes
	and a URI for each. Details: _docs/hid.md_.

Device states: *opening*, *running*, *silent* (open, no valid frame for a
while), *ended* (a replay reached its end), *vanished* (the node went away; it
may come back), *failed* (see the status message), *stopped*. A device that
cannot be opened at start is logged and skipped; the daemon serves the others.

# EXIT STATUS

*0*
	Stopped by SIGTERM or SIGINT, or *--help*/*--version*.

*1*
	A bad configuration file or *--param*, a socket that cannot be created
	(or another imud listening on it), a bad activated socket, an unknown
	*group*, or a failure to drop root.

*2*
	A bad command line (unknown option, missing argument).

# EXAMPLES

Try it without hardware, as an ordinary user:

```
imud -d 'sim:?rate=200' --no-state
```

Replay a recording as fast as possible with the static method:

```
imud -d 'replay:desk.csv?speed=max' \\
     -p method=static -p static_end=20
```

Reload the configuration of the running service, and watch what it does:

```
systemctl reload imud
journalctl -u imud -f
```

# SEE ALSO

*imuctl*(1), *imud.conf*(5), *imud-protocol*(7), *gpsd*(8), *systemd.service*(5),
*systemd.socket*(5), *sd_notify*(3), *udev*(7)
