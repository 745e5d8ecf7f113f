# i2c-icm42688: an ICM-42688-P played on i2c-stub (0x68), data-ready on a gpio-sim line.
# Proves: imud's i2c: backend runs the ICM-42688-P core over SMBus (REG_BANK_SEL, soft reset
# polled on INT_STATUS RESET_DONE, bank-0 configuration, PWR_MGMT0 last), reads the data
# registers once per data-ready edge (fifo=0: i2c-stub's FIFO_DATA does not pop), stamps each
# sample with the kernel's GPIO event time, and the client gets the played values within half
# an LSB of the configured ranges.
#@ modules: i2c-dev i2c-stub gpio-sim
#@ binaries: imud imuctl kt-imu-i2c kt-check
#@ timeout: 90
kt_load i2c-dev
kt_load_fresh i2c-stub chip_addr=0x68
kt_load gpio-sim
kt_gpio_sim drdy 4
bus=$(kt_i2c_stub_bus) || kt_fail "i2c-stub made no /dev/i2c-N"
kt_log "i2c-stub on /dev/i2c-$bus, data-ready on $KT_GPIO_CHIP line 0"

kt_bg player.log kt-imu-i2c --chip icm42688 --bus "/dev/i2c-$bus" \
    --pull "$KT_GPIO_LINES/sim_gpio0/pull" --truth truth.csv --period-ms 50 --ready player.ready
kt_wait 10 -e player.ready || { cat player.log; kt_fail "player did not start: $(tail -n1 player.log)"; }
grep -q 'SMBus-only' player.log || kt_fail "the adapter is not SMBus-only: $(head -n1 player.log)"
imuctl devices --scan --i2c "/dev/i2c-$bus" > scan.txt || kt_fail "imuctl devices --scan --i2c failed: $(tail -n1 scan.txt)"
grep -q "^0x68 *icm42688 " scan.txt || kt_fail "the scan did not find icm42688 at 0x68: $(cat scan.txt)"

kt_start_imud "i2c:/dev/i2c-$bus?chip=icm42688&addr=0x68&fifo=0&odr=100&drdy=$KT_GPIO_CHIP:0"
kt_wait_running 20
kt_record 40 rec.csv
imuctl -s "$KT_SOCK" -j devices > devices.json
cat player.log devices.json
kt_check rec.csv "" --min 40 --by time
grep -q '"bus_errors":0' devices.json || kt_fail "imud counted bus errors: $(grep -o '"stats":{[^}]*}' devices.json)"
