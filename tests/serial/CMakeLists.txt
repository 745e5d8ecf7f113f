# serial_tests: the serial protocol decoders (pure byte stream → samples), no hardware.
file(GLOB SERIAL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(serial_tests ${SERIAL_TEST_SOURCES})
target_link_libraries(serial_tests PRIVATE imud_devices imud_chip_models GTest::gtest_main)
gtest_discover_tests(serial_tests DISCOVERY_TIMEOUT 30)
# The docs check reads docs/serial.md and man/imud.8.scd from the source tree.
target_compile_definitions(serial_tests PRIVATE IMUD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
