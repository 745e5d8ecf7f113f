# libFuzzer targets, one per parser of outside bytes (docs/fuzzing.md). Built only with
# IMUD_BUILD_FUZZ=ON and clang; tests/fuzz/run configures build-fuzz with the sanitizer flags
# (-fsanitize=fuzzer-no-link,address,undefined for everything, the libraries included).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "IMUD_BUILD_FUZZ needs clang (CXX=clang++-14); use tests/fuzz/run")
endif()

# name -> the libraries its entry point lives in
set(IMUD_FUZZ_TARGETS
    "request:imud_ipc"
    "gpsd_watch:imud_ipc"
    "gpsd_tpv:imud_ipc"
    "uri:imud_devices"
    "config:imud_daemon"
    "log_csv:imud_devices"
    "serial_vectornav:imud_devices"
    "serial_witmotion:imud_devices"
    "serial_mip:imud_devices"
    "serial_text:imud_devices"
    "serial_bno055:imud_devices"
    "hid_descriptor:imud_devices"
    "hid_report:imud_devices"
    "iio_scan:imud_devices"
    "state_json:imud_daemon")

set(_all "")
foreach(entry IN LISTS IMUD_FUZZ_TARGETS)
  string(REPLACE ":" ";" parts "${entry}")
  list(GET parts 0 name)
  list(GET parts 1 lib)
  add_executable(fuzz_${name} ${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${lib})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  # One translation unit each; the unity build would gain nothing.
  set_target_properties(fuzz_${name} PROPERTIES UNITY_BUILD OFF)
  list(APPEND _all fuzz_${name})
endforeach()
add_custom_target(fuzz_all DEPENDS ${_all})
