# i2c-bno055: a BNO055 played on i2c-stub (0x28), polled (the chip has no data-ready line here).
# Proves: `imuctl devices --scan --i2c` finds it by CHIP_ID at 0x28; imud's i2c: backend runs the
# BNO055 core over SMBus (PAGE_ID, CONFIG mode, UNIT_SEL, AMG mode) and reads the 51 bytes
# from ACC_DATA in I2C-block pieces of at most 32, and the client gets the played accel, gyro,
# magnetometer and temperature within half an LSB. The player steps 40 times a second and imud
# polls 10 times, so every read finds a new sample (never a repeat; the skipped ones are gaps).
#@ modules: i2c-dev i2c-stub gpio-sim
#@ binaries: imud imuctl kt-imu-i2c kt-check
#@ timeout: 90
kt_load i2c-dev
kt_load_fresh i2c-stub chip_addr=0x28
kt_load gpio-sim
kt_gpio_sim drdy 4
bus=$(kt_i2c_stub_bus) || kt_fail "i2c-stub made no /dev/i2c-N"
kt_log "i2c-stub on /dev/i2c-$bus (the player's gpio-sim line is not read)"

kt_bg player.log kt-imu-i2c --chip bno055 --bus "/dev/i2c-$bus" \
    --pull "$KT_GPIO_LINES/sim_gpio0/pull" --truth truth.csv --period-ms 25 --ready player.ready
kt_wait 10 -e player.ready || { cat player.log; kt_fail "player did not start: $(tail -n1 player.log)"; }
grep -q 'SMBus-only' player.log || kt_fail "the adapter is not SMBus-only: $(head -n1 player.log)"
imuctl devices --scan --i2c "/dev/i2c-$bus" > scan.txt || kt_fail "imuctl devices --scan --i2c failed: $(tail -n1 scan.txt)"
grep -q "^0x28 *bno055 " scan.txt || kt_fail "the scan did not find bno055 at 0x28: $(cat scan.txt)"

kt_start_imud "i2c:/dev/i2c-$bus?chip=bno055&addr=0x28&rate=10"
kt_wait_running 20
kt_record 40 rec.csv
imuctl -s "$KT_SOCK" -j devices > devices.json
cat player.log devices.json
kt_check rec.csv "" --min 40 --by value --max-gaps 1
grep -q '"bus_errors":0' devices.json || kt_fail "imud counted bus errors: $(grep -o '"stats":{[^}]*}' devices.json)"
