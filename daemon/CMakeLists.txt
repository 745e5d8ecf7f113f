# imud: the daemon. Everything but main.cpp is a library so the tests can drive it in-process.
add_library(imud_daemon STATIC
  config.cpp state_store.cpp systemd.cpp privileges.cpp log.cpp device_json.cpp
  device_manager.cpp device_opener.cpp request_handler.cpp usb_autoadd.cpp daemon.cpp
  outputs.cpp configured_outputs.cpp config_values.cpp nmea_config.cpp mqtt_config.cpp
  gpsd_config.cpp gpsd_output.cpp wall_clock.cpp position_config.cpp declination.cpp
  gpsd_position.cpp heading_reference.cpp mount_config.cpp
  self_test_request.cpp
  calibration_store.cpp calibration_collector.cpp calibration_requests.cpp
  capture.cpp capture_config.cpp capture_files.cpp capture_request.cpp)
target_include_directories(imud_daemon PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(imud_daemon PUBLIC imud_estimator imud_devices imud_ipc
                      PkgConfig::TOMLPP PkgConfig::SYSTEMD nlohmann_json::nlohmann_json Threads::Threads
                      PkgConfig::ZLIB)

add_executable(imud main.cpp)
target_link_libraries(imud PRIVATE imud_daemon CLI11::CLI11)
target_compile_definitions(imud PRIVATE IMUD_VERSION="${PROJECT_VERSION}")
install(TARGETS imud RUNTIME DESTINATION ${CMAKE_INSTALL_SBINDIR})
