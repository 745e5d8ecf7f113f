# Integration tests: the real imud and imuctl binaries, real sockets, real processes (Python 3).
find_program(PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
foreach(t protocol lifecycle imuctl replay_equivalence serial hotplug hostile gpsd mqtt nmea time
          heading mount bno055 selftest calibration capture)
  add_test(NAME daemon_${t}
           COMMAND ${PYTHON3} -m unittest -v test_${t}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(daemon_${t} PROPERTIES
    TIMEOUT 300
    ENVIRONMENT "IMUD_BUILD_DIR=${CMAKE_BINARY_DIR};IMUD_BIN=$<TARGET_FILE:imud>;IMUCTL_BIN=$<TARGET_FILE:imuctl>;IMUD_DATA_DIR=${IMUD_DATA_DIR};PYTHONDONTWRITEBYTECODE=1")
endforeach()

# In-process units of the daemon: config parsing, the state store, the USB auto-add, the
# wall clock.
add_executable(daemon_unit_tests config_test.cpp device_manager_test.cpp state_store_test.cpp
               nmea_config_test.cpp heading_reference_test.cpp position_config_test.cpp
               mount_config_test.cpp device_mount_test.cpp usb_autoadd_test.cpp wall_clock_test.cpp
               device_state_test.cpp self_test_request_test.cpp calibration_store_test.cpp
               capture_test.cpp)
target_link_libraries(daemon_unit_tests PRIVATE imud_daemon GTest::gtest_main)
gtest_discover_tests(daemon_unit_tests DISCOVERY_TIMEOUT 30)

# The hardened imud.service: its systemd-analyze exposure (at most 4.0), and imud started with the
# unit's ExecStart under the unit's sandbox, applied without systemd (needs root, python3-seccomp).
add_test(NAME daemon_unit_hardening
         COMMAND ${PYTHON3} -m unittest -v test_unit_hardening
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
# Not under the sanitizers: the unit's syscall filter has no ptrace, which LeakSanitizer's
# exit-time scan needs (the test is about the unit; the daemon is sanitized by the others).
set_tests_properties(daemon_unit_hardening PROPERTIES
  LABELS no_sanitizer
  TIMEOUT 120
  ENVIRONMENT "IMUD_UNIT=${CMAKE_BINARY_DIR}/udev/imud.service;IMUD_BUILD_DIR=${CMAKE_BINARY_DIR};IMUD_BIN=$<TARGET_FILE:imud>;IMUCTL_BIN=$<TARGET_FILE:imuctl>;PYTHONDONTWRITEBYTECODE=1")
