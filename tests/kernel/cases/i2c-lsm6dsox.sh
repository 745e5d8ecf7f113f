# i2c-lsm6dsox: an LSM6DSOX played on i2c-stub (0x6a), data-ready on a gpio-sim line.
# Proves: imud's i2c: backend runs the LSM6DSOX core over SMBus (FUNC_CFG_ACCESS, CTRL3_C
# SW_RESET polled until it clears, BDU + IF_INC, rates and ranges), reads STATUS_REG and the
# 14 output bytes once per data-ready edge (fifo=0: i2c-stub's FIFO_DATA_OUT does not pop),
# stamps each sample with the kernel's GPIO event time, and the client gets the played values
# within half an LSB of the configured ranges.
#@ modules: i2c-dev i2c-stub gpio-sim
#@ binaries: imud imuctl kt-imu-i2c kt-check
#@ timeout: 90
kt_played_i2c_chip lsm6dsox 0x6a 50
kt_start_imud "i2c:/dev/i2c-$bus?chip=lsm6dsox&addr=0x6a&fifo=0&odr=104&drdy=$KT_GPIO_CHIP:0"
kt_wait_running 20
kt_check_played --min 40 --by time
