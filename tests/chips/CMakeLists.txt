# chips_tests: chip drivers (devices/chips/) against the register models (tests/chip_models/).
# Every *.cpp here is a test source, so each chip family adds its own file.
file(GLOB CHIPS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(chips_tests ${CHIPS_TEST_SOURCES})
target_link_libraries(chips_tests PRIVATE imud_chip_models GTest::gtest_main)
# Each chip family's file has its own Rig and constants: no unity batches here.
set_target_properties(chips_tests PROPERTIES UNITY_BUILD OFF)
gtest_discover_tests(chips_tests DISCOVERY_TIMEOUT 30)
