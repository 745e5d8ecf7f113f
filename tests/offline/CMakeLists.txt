# Offline front end tests: CSV log units (offline_tests) and CLI tests running the real imuctl.

# log_csv.cpp belongs to imud_devices (its CMakeLists globs devices/*.cpp); until that library
# exists and contains it, compile it in here so these tests never wait for another folder.
set(offline_log_csv_src "")
set(offline_have_devices_lib OFF)
if(TARGET imud_devices)
  get_target_property(offline_dev_srcs imud_devices SOURCES)
  foreach(src IN LISTS offline_dev_srcs)
    if(src MATCHES "log_csv\\.cpp$")
      set(offline_have_devices_lib ON)
    endif()
  endforeach()
endif()
if(NOT offline_have_devices_lib)
  set(offline_log_csv_src ${PROJECT_SOURCE_DIR}/devices/log_csv.cpp)
endif()

add_executable(offline_tests
  log_csv_test.cpp
  ${offline_log_csv_src})
target_include_directories(offline_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(offline_tests PRIVATE GTest::gtest_main)
if(offline_have_devices_lib)
  target_link_libraries(offline_tests PRIVATE imud_devices)
endif()
target_compile_definitions(offline_tests PRIVATE IMUD_DATA_DIR_DEFAULT="${IMUD_DATA_DIR}")
gtest_discover_tests(offline_tests
  PROPERTIES ENVIRONMENT IMUD_DATA_DIR=${IMUD_DATA_DIR}
  DISCOVERY_TIMEOUT 30)

# CLI tests: the real imuctl binary on generated files and the recorded trials.
if(TARGET imuctl AND TARGET imud_estimator)
  add_executable(offline_cli_tests imuctl_offline_test.cpp imuctl_declination_test.cpp
                                 imuctl_allan_test.cpp
                                 ${offline_log_csv_src})
  target_include_directories(offline_cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(offline_cli_tests PRIVATE imud_estimator nlohmann_json::nlohmann_json
                        GTest::gtest_main)
  if(offline_have_devices_lib)
    target_link_libraries(offline_cli_tests PRIVATE imud_devices)
  endif()
  target_compile_definitions(offline_cli_tests PRIVATE
    IMUCTL_PATH="$<TARGET_FILE:imuctl>"
    IMUD_PAPER_PLOTS_PATH="${PROJECT_SOURCE_DIR}/tools/paper_plots.py"
    IMUD_ALLAN_PLOT_PATH="${PROJECT_SOURCE_DIR}/tools/allan_plot.py"
    IMUD_DATA_DIR_DEFAULT="${IMUD_DATA_DIR}")
  add_dependencies(offline_cli_tests imuctl)
  # The plot test runs tools/paper_plots.py from the source tree (IMUD_PAPER_PLOTS_PATH), so
  # a build directory outside the tree works too.
  gtest_discover_tests(offline_cli_tests
    PROPERTIES ENVIRONMENT "IMUD_DATA_DIR=${IMUD_DATA_DIR}"
    DISCOVERY_TIMEOUT 30)
endif()

# imuctl selftest's judgement (tools/imuctl/selftest_report.cpp) on synthetic captures.
if(TARGET imud_estimator)
  add_executable(selftest_report_tests selftest_report_test.cpp
                 ${PROJECT_SOURCE_DIR}/tools/imuctl/selftest_report.cpp)
  target_include_directories(selftest_report_tests PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(selftest_report_tests PRIVATE imud_estimator nlohmann_json::nlohmann_json
                        CLI11::CLI11 GTest::gtest_main)
  gtest_discover_tests(selftest_report_tests DISCOVERY_TIMEOUT 30)
endif()
