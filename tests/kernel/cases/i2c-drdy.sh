# i2c-drdy: an MPU-9250 (+ AK8963 through the bypass) played on i2c-stub, data-ready on a
# gpio-sim line. Proves: imud's i2c: backend probes and configures the chip over SMBus (i2c-stub
# has no I2C_FUNC_I2C, so I2C_RDWR is impossible), reads one sample per data-ready edge, stamps
# it with the kernel's GPIO event time, and the client gets the played values within one LSB.
#@ modules: i2c-dev i2c-stub gpio-sim
#@ binaries: imud imuctl kt-mpu9250-i2c kt-check
#@ timeout: 90
kt_load i2c-dev
kt_load_fresh i2c-stub chip_addr=0x68,0x0c
kt_load gpio-sim
kt_gpio_sim drdy 4
bus=$(kt_i2c_stub_bus) || kt_fail "i2c-stub made no /dev/i2c-N"
kt_log "i2c-stub on /dev/i2c-$bus, data-ready on $KT_GPIO_CHIP line 0"

# 50 ms between samples leaves imud time to read each one before the next is written, even
# when TCG runs slowly on a loaded host.
kt_bg player.log kt-mpu9250-i2c --bus "/dev/i2c-$bus" --pull "$KT_GPIO_LINES/sim_gpio0/pull" \
    --truth truth.csv --period-ms 50 --ready player.ready
kt_wait 10 -e player.ready || { cat player.log; kt_fail "player did not start: $(tail -n1 player.log)"; }
grep -q 'SMBus-only' player.log || kt_fail "the adapter is not SMBus-only: $(head -n1 player.log)"

kt_start_imud "i2c:/dev/i2c-$bus?chip=mpu9250&addr=0x68&fifo=0&odr=100&drdy=$KT_GPIO_CHIP:0"
kt_wait_running 20
kt_record 40 rec.csv
imuctl -s "$KT_SOCK" -j devices > devices.json
cat player.log devices.json
kt_check rec.csv "" --min 40 --by time --mag
grep -q '"bus_errors":0' devices.json || kt_fail "imud counted bus errors: $(grep -o '"stats":{[^}]*}' devices.json)"
