# ipc_tests: request parser, encoders, WATCH, paths, client, and the server over real sockets.
add_executable(ipc_tests
  test_request.cpp
  test_messages.cpp
  test_iso_time.cpp
  test_watch.cpp
  test_lin_acc.cpp
  test_device_att.cpp
  test_paths.cpp
  test_client.cpp
  test_server.cpp
  test_server_limits.cpp
  test_server_hostile.cpp
  test_server_later.cpp
  test_server_privilege.cpp
  test_peer.cpp
  mqtt_topics_test.cpp
  mqtt_output_test.cpp)
target_link_libraries(ipc_tests PRIVATE imud_ipc GTest::gtest_main)
# A test that skips (no user with a supplementary group here) shows as skipped, not passed.
gtest_discover_tests(ipc_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120
                     SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")

# A server with a fake handler and a synthetic 100 Hz device, for the Python protocol test
# (and for trying clients by hand: ipc_test_server /tmp/x.sock).
add_executable(ipc_test_server ipc_test_server.cpp)
target_link_libraries(ipc_test_server PRIVATE imud_ipc)
# test_server_hostile runs it under a low RLIMIT_NOFILE.
add_dependencies(ipc_tests ipc_test_server)
set_source_files_properties(test_server_hostile.cpp PROPERTIES COMPILE_DEFINITIONS
  "IMUD_IPC_TEST_SERVER=\"$<TARGET_FILE:ipc_test_server>\"")

add_test(NAME ipc_python_client
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/protocol_client_test.py
                 $<TARGET_FILE:ipc_test_server>)
set_tests_properties(ipc_python_client PROPERTIES TIMEOUT 60)

# Prints encode cost, idle publish cost and sample→client latency (not run by ctest).
add_executable(ipc_latency_probe ipc_latency_probe.cpp)
target_link_libraries(ipc_latency_probe PRIVATE imud_ipc)

# The NMEA 0183 output: the sentence encoder and the UDP/TCP output over loopback sockets.
add_executable(ipc_nmea_tests nmea_sentences_test.cpp nmea_output_test.cpp nmea_gpsd_test.cpp)
target_link_libraries(ipc_nmea_tests PRIVATE imud_ipc GTest::gtest_main)
gtest_discover_tests(ipc_nmea_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)

# The gpsd listener's dialect and the TCP listening sockets.
add_executable(ipc_gpsd_tests gpsd_dialect_test.cpp tpv_test.cpp)
target_link_libraries(ipc_gpsd_tests PRIVATE imud_ipc GTest::gtest_main)
gtest_discover_tests(ipc_gpsd_tests DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
