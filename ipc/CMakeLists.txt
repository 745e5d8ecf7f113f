# ipc: the JSON-lines protocol over a Unix socket (codec, server, client, default paths).
find_package(Git QUIET)
set(IMUD_IPC_REV "${PROJECT_VERSION}")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --tags
                  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                  OUTPUT_VARIABLE _imud_git_rev OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET RESULT_VARIABLE _imud_git_rc)
  if(_imud_git_rc EQUAL 0 AND _imud_git_rev)
    set(IMUD_IPC_REV "${_imud_git_rev}")
  endif()
endif()

add_library(imud_ipc STATIC
  request.cpp
  messages.cpp
  iso_time.cpp
  imud_dialect.cpp
  tcp_listen.cpp
  tcp_connect.cpp
  gpsd/gpsd_dialect.cpp
  gpsd/tpv.cpp
  watch.cpp
  server.cpp
  client.cpp
  paths.cpp
  peer.cpp
  socket_file.cpp
  nmea/sentences.cpp
  nmea/address.cpp
  nmea/nmea_output.cpp)
target_include_directories(imud_ipc PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(imud_ipc PUBLIC nlohmann_json::nlohmann_json Threads::Threads)
# Only messages.cpp uses them; set on the file so a new revision recompiles one file.
set_source_files_properties(messages.cpp PROPERTIES COMPILE_DEFINITIONS
  "IMUD_IPC_RELEASE=\"${PROJECT_VERSION}\";IMUD_IPC_REV=\"${IMUD_IPC_REV}\"")
add_subdirectory(mqtt)
