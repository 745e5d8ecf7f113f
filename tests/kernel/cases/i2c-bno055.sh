# i2c-bno055: a BNO055 played on i2c-stub (0x28), polled (the chip has no data-ready line here).
# Proves: `imuctl devices --scan --i2c` finds it by CHIP_ID at 0x28; imud's i2c: backend runs the
# BNO055 core over SMBus (PAGE_ID, CONFIG mode, UNIT_SEL, AMG mode) and reads the 51 bytes
# from ACC_DATA in I2C-block pieces of at most 32, and the client gets the played accel, gyro,
# magnetometer and temperature within half an LSB. The player steps 40 times a second and imud
# polls 10 times, so every read finds a new sample (never a repeat; the skipped ones are gaps).
#@ modules: i2c-dev i2c-stub gpio-sim
#@ binaries: imud imuctl kt-imu-i2c kt-check
#@ timeout: 90
kt_played_i2c_chip bno055 0x28 25
kt_start_imud "i2c:/dev/i2c-$bus?chip=bno055&addr=0x28&rate=10"
kt_wait_running 20
kt_check_played --min 40 --by value --max-gaps 1
