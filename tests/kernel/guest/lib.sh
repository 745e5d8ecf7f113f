# Helpers for kernel-tier cases (tests/kernel/cases/*.sh), sourced by the guest's init into
# each case's shell. A case runs in /tmp/<case> ($KT_DIR), as root, with /kt/bin on PATH. It
# passes by exiting 0; kt_fail says why it did not. Everything it starts with kt_bg is killed
# when it ends (and init kills whatever is left anyway).

KT_PIDS=""
KT_SOCK=$KT_DIR/imud.sock

# kt_fail WHY...: the one-line reason the host prints after "FAIL <case>:", then exit.
kt_fail() {
    echo "$*" > /tmp/kt_reason
    echo "kt_fail: $*"
    exit 1
}

kt_log() { echo "$(cut -d' ' -f1 /proc/uptime) $*"; }

kt_cleanup() {
    local p
    for p in $KT_PIDS; do kill "$p" 2>/dev/null; done
    for p in $KT_PIDS; do wait "$p" 2>/dev/null; done
    KT_PIDS=""
}
trap kt_cleanup EXIT

# kt_bg LOG CMD ARGS...: starts CMD in the background, output to LOG; the pid is in $KT_PID.
kt_bg() {
    local log=$1
    shift
    "$@" > "$log" 2>&1 &
    KT_PID=$!
    KT_PIDS="$KT_PID $KT_PIDS"
}

# kt_load MODULE [PARAM=VALUE...]: insmod MODULE after its dependencies (the host listed them in
# /kt/mod/MODULE.load; the case must name MODULE in its "#@ modules:" line). A module already
# loaded stays as it is (its parameters are not changed).
# kt_load_fresh MODULE [PARAM...]: loads MODULE anew, unloading it first when an earlier case of
# this boot loaded it (with other parameters, or with state such as i2c-stub's registers).
kt_load_fresh() {
    local name
    name=$(echo "$1" | tr - _)
    if [ -d "/sys/module/$name" ]; then rmmod "$name" || kt_fail "cannot unload $1 (still in use)"; fi
    kt_load "$@"
}

kt_load() {
    local m=$1 ko name last
    shift
    [ -f "/kt/mod/$m.load" ] || kt_fail "module $m is not in the initramfs (add it to the case's '#@ modules:' line)"
    last=$(tail -n1 "/kt/mod/$m.load")
    while read -r ko; do
        name=$(echo "${ko%.ko}" | tr - _)
        [ -d "/sys/module/$name" ] && continue
        if [ "$ko" = "$last" ]; then
            insmod "/kt/mod/$ko" "$@" || kt_fail "insmod $ko $* failed"
        else
            insmod "/kt/mod/$ko" || kt_fail "insmod $ko (needed by $m) failed"
        fi
    done < "/kt/mod/$m.load"
    # A built-in module has an empty list; nothing to do.
    return 0
}

kt_configfs() {
    [ -d /sys/kernel/config ] || kt_fail "no /sys/kernel/config (configfs missing)"
    grep -q ' /sys/kernel/config ' /proc/mounts || mount -t configfs none /sys/kernel/config ||
        kt_fail "cannot mount configfs"
}

# kt_wait SECONDS TEST-ARGS...: polls `test TEST-ARGS` every 0.1 s; false after SECONDS.
kt_wait() {
    local n=$(($1 * 10))
    shift
    while [ $n -gt 0 ]; do
        test "$@" && return 0
        sleep 0.1
        n=$((n - 1))
    done
    return 1
}

# kt_i2c_stub_bus: prints N of the /dev/i2c-N that i2c-stub created.
kt_i2c_stub_bus() {
    local a
    for a in /sys/class/i2c-dev/i2c-*; do
        grep -q 'SMBus stub' "$a/name" 2>/dev/null && { echo "${a##*/i2c-}"; return 0; }
    done
    return 1
}

# kt_gpio_sim NAME LINES: makes a live gpio-sim chip with one bank of LINES lines and sets
# KT_GPIO_CHIP (gpiochipN) and KT_GPIO_LINES (the sysfs dir holding sim_gpio<L>/pull).
kt_gpio_sim() {
    local c=/sys/kernel/config/gpio-sim/$1
    kt_configfs
    # An earlier case of this boot may have left a chip of that name live: take it down first.
    if [ -d "$c" ]; then
        echo 0 > "$c/live" 2>/dev/null
        rmdir "$c/bank0" "$c" || kt_fail "cannot remove the earlier gpio-sim chip $1"
    fi
    mkdir -p "$c/bank0" || kt_fail "cannot make gpio-sim chip $1"
    echo "$2" > "$c/bank0/num_lines" && echo 1 > "$c/live" || kt_fail "cannot bring gpio-sim chip $1 live"
    KT_GPIO_CHIP=$(cat "$c/bank0/chip_name")
    KT_GPIO_LINES=/sys/devices/platform/$(cat "$c/dev_name")/$KT_GPIO_CHIP
    [ -e "/dev/$KT_GPIO_CHIP" ] || kt_fail "gpio-sim made no /dev/$KT_GPIO_CHIP"
}

# kt_played_i2c_chip CHIP ADDR PERIOD_MS: i2c-stub holding only ADDR, a gpio-sim data-ready
# line, and kt-imu-i2c playing CHIP there every PERIOD_MS; checks the adapter is SMBus-only and
# that `imuctl devices --scan --i2c` finds CHIP at ADDR. Sets $bus (the N of /dev/i2c-N).
kt_played_i2c_chip() {
    kt_load i2c-dev
    kt_load_fresh i2c-stub chip_addr="$2"
    kt_load gpio-sim
    kt_gpio_sim drdy 4
    bus=$(kt_i2c_stub_bus) || kt_fail "i2c-stub made no /dev/i2c-N"
    kt_log "i2c-stub on /dev/i2c-$bus, $1 at $2, data-ready on $KT_GPIO_CHIP line 0"
    kt_bg player.log kt-imu-i2c --chip "$1" --bus "/dev/i2c-$bus" \
        --pull "$KT_GPIO_LINES/sim_gpio0/pull" --truth truth.csv --period-ms "$3" --ready player.ready
    kt_wait 10 -e player.ready || { cat player.log; kt_fail "player did not start: $(tail -n1 player.log)"; }
    grep -q 'SMBus-only' player.log || kt_fail "the adapter is not SMBus-only: $(head -n1 player.log)"
    imuctl devices --scan --i2c "/dev/i2c-$bus" > scan.txt || kt_fail "imuctl devices --scan --i2c failed: $(tail -n1 scan.txt)"
    grep -q "^$2 *$1 " scan.txt || kt_fail "the scan did not find $1 at $2: $(cat scan.txt)"
}

# kt_check_played KT_CHECK_ARGS...: records 40 samples from the running imud and checks them
# against the player's truth (kt_check rec.csv "" ARGS), and that imud counted no bus error.
kt_check_played() {
    kt_record 40 rec.csv
    imuctl -s "$KT_SOCK" -j devices > devices.json
    cat player.log devices.json
    kt_check rec.csv "" "$@"
    grep -q '"bus_errors":0' devices.json || kt_fail "imud counted bus errors: $(grep -o '"stats":{[^}]*}' devices.json)"
}

# kt_start_imud URI...: runs imud in the foreground of a background job on $KT_SOCK with these
# devices and no config or state; waits until the socket exists.
kt_start_imud() {
    local args="" u
    for u in "$@"; do args="$args -d $u"; done
    # shellcheck disable=SC2086
    kt_bg "$KT_DIR/imud.log" imud -c "" -u "" --no-state -s "$KT_SOCK" $args
    KT_IMUD_PID=$KT_PID
    kt_wait 15 -S "$KT_SOCK" || { cat "$KT_DIR/imud.log"; kt_fail "imud did not listen within 15 s: $(tail -n1 "$KT_DIR/imud.log")"; }
}

# kt_imud_alive: fails the case, with imud's last words, when imud has exited.
kt_imud_alive() {
    kill -0 "$KT_IMUD_PID" 2>/dev/null || { cat "$KT_DIR/imud.log"; kt_fail "imud exited: $(tail -n1 "$KT_DIR/imud.log")"; }
}

# kt_wait_running SECONDS: waits until imud reports its (only) device running; else fails
# with the device's state and error.
kt_wait_running() {
    local n=$(($1 * 5))
    while [ $n -gt 0 ]; do
        kt_imud_alive
        imuctl -s "$KT_SOCK" -j devices > "$KT_DIR/devices.json" 2>&1
        grep -q '"state":"running"' "$KT_DIR/devices.json" && return 0
        sleep 0.2
        n=$((n - 1))
    done
    cat "$KT_DIR/imud.log" "$KT_DIR/devices.json"
    kt_fail "device not running after $1 s: $(tr -d '\n' < "$KT_DIR/devices.json" | cut -c1-300)"
}

# kt_record N FILE: records N raw samples of the only device as CSV (imuctl record), ≤ 30 s.
kt_record() {
    timeout -s KILL 30 imuctl -s "$KT_SOCK" record -n "$1" "$2" > "$KT_DIR/record.log" 2>&1 ||
        { cat "$KT_DIR/record.log"; kt_imud_alive; kt_fail "imuctl record failed: $(tail -n1 "$KT_DIR/record.log")"; }
}

# USB gadgets (configfs, libcomposite) on dummy_hcd's UDC, for the USB cases.
# kt_gadget NAME VID PID SERIAL PRODUCT: makes gadget NAME (VID, PID in hex without 0x) with
# one configuration c.1, not yet bound; KT_GADGET is its directory. Add functions under
# $KT_GADGET/functions, link them into $KT_GADGET/configs/c.1, then kt_gadget_bind. The gadget
# is unbound and taken apart when the case ends, so the next case starts with a free UDC.
kt_gadget() {
    local g=/sys/kernel/config/usb_gadget/$1
    kt_configfs
    [ -d /sys/kernel/config/usb_gadget ] || kt_fail "no configfs usb_gadget (libcomposite not loaded?)"
    mkdir "$g" || kt_fail "cannot make USB gadget $1"
    KT_GADGET=$g
    trap 'kt_cleanup; kt_gadget_remove' EXIT
    echo "0x$2" > "$g/idVendor" && echo "0x$3" > "$g/idProduct" && mkdir "$g/strings/0x409" &&
        echo "$4" > "$g/strings/0x409/serialnumber" && echo "imud kernel tier" > "$g/strings/0x409/manufacturer" &&
        echo "$5" > "$g/strings/0x409/product" && mkdir "$g/configs/c.1" ||
        kt_fail "cannot set up USB gadget $1"
}

# kt_gadget_bind: plugs the gadget in (binds it to the first UDC, dummy_hcd's dummy_udc.0).
kt_gadget_bind() {
    local udc
    udc=$(ls /sys/class/udc 2>/dev/null | head -n1)
    [ -n "$udc" ] || kt_fail "no UDC in /sys/class/udc (dummy_hcd not loaded?)"
    echo "$udc" > "$KT_GADGET/UDC" || kt_fail "cannot bind gadget $KT_GADGET to $udc (UDC busy? $(cat /sys/kernel/config/usb_gadget/*/UDC 2>/dev/null | tr '\n' ' '))"
}

# kt_gadget_unbind: unplugs it, after stopping the HID player (see kt_hid_player_stop).
kt_gadget_unbind() {
    kt_hid_player_stop
    echo "" > "$KT_GADGET/UDC" || kt_fail "cannot unbind gadget $KT_GADGET"
}

kt_gadget_remove() {
    local g=$KT_GADGET f
    [ -n "$g" ] && [ -d "$g" ] || return 0
    kt_hid_player_stop
    echo "" > "$g/UDC" 2>/dev/null
    for f in "$g"/configs/c.1/*.*; do [ -L "$f" ] && rm "$f"; done
    rmdir "$g"/configs/c.1/strings/* "$g"/configs/c.1 "$g"/functions/* "$g"/strings/* "$g" 2>/dev/null
    KT_GADGET=""
}

# kt_hid_sensor_gadget: the HID Sensors hub of the USB cases (kt-hid-gadget's descriptor on one
# usb_f_hid function of gadget 1209:0001, serial KT-HID-0001), not yet bound; the player writes
# /dev/hidg0 once it is. no_out_endpoint: SET_REPORT comes through ep0 and read() (f_hid STALLs
# it otherwise).
kt_hid_sensor_gadget() {
    local f
    kt_gadget hidsens 1209 0001 KT-HID-0001 "imud kernel tier HID Sensors hub"
    f=$KT_GADGET/functions/hid.usb0
    mkdir "$f" || kt_fail "cannot make the HID function (usb_f_hid)"
    kt-hid-gadget desc "$KT_DIR/desc.bin" > "$KT_DIR/desc.log" || kt_fail "$(cat "$KT_DIR/desc.log")"
    echo 16 > "$f/report_length" && echo 1 > "$f/no_out_endpoint" &&
        cat "$KT_DIR/desc.bin" > "$f/report_desc" && echo 0 > "$f/protocol" &&
        echo 0 > "$f/subclass" || kt_fail "cannot configure hid.usb0"
    ln -s "$f" "$KT_GADGET/configs/c.1/" || kt_fail "cannot link hid.usb0 into the configuration"
}

# kt_hid_player PERIOD_MS: plays the shared trajectory on /dev/hidg0 (kt-hid-gadget play: a
# report burst every PERIOD_MS, truth.csv the values sent, features.log what the host set) in
# the background until the case ends or the gadget is unbound; returns once it is writing. The
# gadget must be bound (/dev/hidg0 exists only then). Started again after a replug, it goes on
# along the trajectory where the last one stopped (truth.csv then holds the new samples only),
# so a bias the estimator relearned would differ from the one it saved.
kt_hid_player() {
    local start=0 last
    kt_wait 10 -e /dev/hidg0 || kt_fail "no /dev/hidg0 (gadget not bound?)"
    last=$(tail -n1 "$KT_DIR/truth.csv" 2>/dev/null | cut -d, -f1)
    case $last in "" | *[!0-9]*) ;; *) start=$((last + 1)) ;; esac
    [ -f "$KT_DIR/player.log" ] && cat "$KT_DIR/player.log" >> "$KT_DIR/player-before.log"
    rm -f "$KT_DIR/player.ready"
    kt_bg "$KT_DIR/player.log" kt-hid-gadget play /dev/hidg0 --truth "$KT_DIR/truth.csv" \
        --period-ms "$1" --features "$KT_DIR/features.log" --ready "$KT_DIR/player.ready" \
        --start "$start"
    KT_HID_PLAYER_PID=$KT_PID
    kt_wait 10 -e "$KT_DIR/player.ready" ||
        { cat "$KT_DIR/player.log"; kt_fail "player did not start: $(tail -n1 "$KT_DIR/player.log")"; }
}

# kt_hid_player_stop: ends the HID player and waits until it is gone, so /dev/hidg0 is closed.
# f_hid's character device must not be open across an unbind: Linux 6.1.0-50 then BUGs in
# cd_forget (list corruption) when the file is finally released (kernel-tier.md, issue 18).
kt_hid_player_stop() {
    local p=${KT_HID_PLAYER_PID:-} rest="" q
    [ -n "$p" ] || return 0
    kill "$p" 2>/dev/null
    wait "$p" 2>/dev/null
    for q in $KT_PIDS; do [ "$q" = "$p" ] || rest="$rest $q"; done
    KT_PIDS=$rest
    KT_HID_PLAYER_PID=""
}

# kt_unload_hid_sensor_hub: takes hid-sensor-hub and its IIO drivers out (an earlier case may
# have loaded them), so that hid-generic, not IIO, gets the hub.
kt_unload_hid_sensor_hub() {
    local m
    for m in hid_sensor_accel_3d hid_sensor_gyro_3d hid_sensor_magn_3d hid_sensor_trigger \
             hid_sensor_iio_common hid_sensor_hub; do
        [ -d "/sys/module/$m" ] && { rmmod "$m" || kt_fail "cannot unload $m (the hub would be IIO)"; }
    done
    return 0
}

# kt_check REC WHAT KT-CHECK-ARGS...: compares the recorded REC with the player's truth.csv
# (kt-check truth), prints the verdict (kept in REC.check) and fails the case with WHAT and the
# verdict's last line when the samples are not the played ones.
kt_check() {
    local rec=$1 what=$2 rc
    shift 2
    kt-check truth "$KT_DIR/truth.csv" "$rec" "$@" > "$rec.check"
    rc=$?
    cat "$rec.check"
    [ $rc -eq 0 ] || kt_fail "${what:+$what: }$(tail -n1 "$rec.check")"
}

# kt_static_bias FILE: asks imud for the bias (into FILE) and sets KT_BIAS to it as "x y z" deg/s
# (a variable, not output: kt_fail in a $(...) would end only the subshell); fails the case when
# there is none or it is still 0 (the static method has not fixed it yet).
kt_static_bias() {
    imuctl -s "$KT_SOCK" -j bias > "$1" || kt_fail "imuctl bias failed: $(cat "$1")"
    KT_BIAS=$(kt_bias_of "$1")
    [ -n "$KT_BIAS" ] || kt_fail "no bias: $(cat "$1")"
    echo "$KT_BIAS" | awk '{ exit !($1 != 0 || $2 != 0 || $3 != 0) }' || kt_fail "the static bias is still 0"
}

# kt_bias_of FILE: "x y z" of the first BIAS object in FILE (deg/s).
kt_bias_of() {
    sed -n 's/.*"class":"BIAS".*"gyro_x":\([^,]*\),"gyro_y":\([^,]*\),"gyro_z":\([^,}]*\).*/\1 \2 \3/p' "$1" | head -n1
}

# kt_same_bias "X Y Z" "X Y Z": true when the two biases agree within 1e-6 deg/s on every axis.
kt_same_bias() {
    echo "$1 $2" | awk '{ for (i = 1; i <= 3; i++) { d = $i - $(i + 3); if (d < 0) d = -d; if (d > 1e-6) exit 1 } }'
}

# kt_usb_node CLASS VID PID: prints the /dev node of class CLASS (hidraw, tty) whose USB
# device has this VID:PID, by walking sysfs up from /sys/class/CLASS/*/device.
kt_usb_node() {
    local n d
    for n in /sys/class/"$1"/*; do
        [ -e "$n/device" ] || continue
        d=$(readlink -f "$n/device")
        while [ -n "$d" ] && [ ! -f "$d/idVendor" ]; do d=${d%/*}; done
        [ -f "$d/idVendor" ] && [ "$(cat "$d/idVendor"):$(cat "$d/idProduct")" = "$2:$3" ] &&
            { echo "/dev/${n##*/}"; return 0; }
    done
    return 1
}

# kt_start_udevd: runs Debian's systemd-udevd (the case needs '#@ debs: udev') in the background
# until the case ends; returns once it answers. A control socket left by an earlier case's
# udevd is removed first, or the wait would end before this one listens.
kt_start_udevd() {
    [ -x /lib/systemd/systemd-udevd ] || kt_fail "no systemd-udevd in the initramfs (the '#@ debs: udev' line)"
    rm -f /run/udev/control
    kt_bg "$KT_DIR/udevd.log" /lib/systemd/systemd-udevd --resolve-names=never
    kt_until 10 udevadm control --ping 2>/dev/null ||
        { cat "$KT_DIR/udevd.log"; kt_fail "systemd-udevd does not answer udevadm control --ping: $(tail -n1 "$KT_DIR/udevd.log")"; }
    kt_log "systemd-udevd $(udevadm --version) running"
}

# kt_until SECONDS CMD ARGS...: runs CMD every 0.1 s until it succeeds; false after SECONDS.
# (kt_wait's arguments are expanded once; this re-runs the command.)
kt_until() {
    local n=$(($1 * 10))
    shift
    while [ $n -gt 0 ]; do
        "$@" && return 0
        sleep 0.1
        n=$((n - 1))
    done
    return 1
}
