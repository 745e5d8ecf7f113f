# The programs the emulated-kernel tier (tests/kernel/run) copies into its guest: players that
# play chips on real kernel interfaces (i2c-stub + gpio-sim, CUSE) from the register models of
# tests/chip_models/, and kt-check, which compares what a client recorded with what they played.
# Nothing here runs on the host; `tests/kernel/run` is the test.
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
add_library(kt_players STATIC players/truth.cpp players/stub_mirror.cpp players/gpio_sim_line.cpp
                              players/played_mpu9250.cpp players/played_icm42688.cpp
                              players/played_lsm6dsox.cpp players/played_bno055.cpp)
target_include_directories(kt_players PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(kt_players PUBLIC imud_chip_models imud_devices)

add_executable(kt-mpu9250-i2c players/mpu9250_i2c_player.cpp)
target_link_libraries(kt-mpu9250-i2c PRIVATE kt_players CLI11::CLI11)

add_executable(kt-imu-i2c players/imu_i2c_player.cpp)
target_link_libraries(kt-imu-i2c PRIVATE kt_players CLI11::CLI11)

add_executable(kt-check players/check_samples.cpp)
target_link_libraries(kt-check PRIVATE kt_players CLI11::CLI11)

# CUSE from libfuse3, linked statically (the guest has no libfuse3.so; Debian's libfuse3-dev has
# the archive). Without the archive the target is not made and the spi-cuse case FAILs saying so.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FUSE3 IMPORTED_TARGET fuse3)
find_library(FUSE3_STATIC NAMES libfuse3.a)
if(FUSE3_FOUND AND FUSE3_STATIC)
  add_executable(kt-mpu9250-cuse players/mpu9250_cuse_player.cpp)
  target_include_directories(kt-mpu9250-cuse SYSTEM PRIVATE ${FUSE3_INCLUDE_DIRS})
  target_link_libraries(kt-mpu9250-cuse PRIVATE kt_players CLI11::CLI11 ${FUSE3_STATIC}
                                                Threads::Threads ${CMAKE_DL_LIBS})
endif()

# The USB cases (hid-hidapi, hid-iio, usb-replug, usb-hotplug, udev-start): a HID Sensors hub played on a
# configfs HID gadget, and a MIP IMU played on a CDC-ACM gadget's tty. They need only the truth
# log and the CSV reader under it (and MIP's checksum), not the chip models.
add_library(kt_usb_players STATIC players/truth.cpp ${CMAKE_SOURCE_DIR}/devices/log_csv.cpp
                                  ${CMAKE_SOURCE_DIR}/devices/serial/checksums.cpp)
target_include_directories(kt_usb_players PUBLIC ${CMAKE_SOURCE_DIR})
add_executable(kt-hid-gadget players/hid_sensor_gadget.cpp)
target_link_libraries(kt-hid-gadget PRIVATE kt_usb_players CLI11::CLI11 Threads::Threads)
add_executable(kt-acm-mip players/acm_mip_gadget.cpp)
target_link_libraries(kt-acm-mip PRIVATE kt_usb_players CLI11::CLI11)
