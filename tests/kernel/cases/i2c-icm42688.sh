# i2c-icm42688: an ICM-42688-P played on i2c-stub (0x68), data-ready on a gpio-sim line.
# Proves: imud's i2c: backend runs the ICM-42688-P core over SMBus (REG_BANK_SEL, soft reset
# polled on INT_STATUS RESET_DONE, bank-0 configuration, PWR_MGMT0 last), reads the data
# registers once per data-ready edge (fifo=0: i2c-stub's FIFO_DATA does not pop), stamps each
# sample with the kernel's GPIO event time, and the client gets the played values within half
# an LSB of the configured ranges.
#@ modules: i2c-dev i2c-stub gpio-sim
#@ binaries: imud imuctl kt-imu-i2c kt-check
#@ timeout: 90
kt_played_i2c_chip icm42688 0x68 50
kt_start_imud "i2c:/dev/i2c-$bus?chip=icm42688&addr=0x68&fifo=0&odr=100&drdy=$KT_GPIO_CHIP:0"
kt_wait_running 20
kt_check_played --min 40 --by time
