# The MQTT output (libmosquitto), part of imud_ipc so that the daemon gets it with the rest.
# libmosquitto is opened when the output starts (mosquitto_loader.cpp): its headers only here,
# not a link, so an imud without [mqtt] does not carry it and OpenSSL in memory.
pkg_check_modules(MOSQUITTO REQUIRED libmosquitto)
target_sources(imud_ipc PRIVATE topics.cpp mqtt_output.cpp mosquitto_loader.cpp)
target_include_directories(imud_ipc SYSTEM PRIVATE ${MOSQUITTO_INCLUDE_DIRS})
target_link_libraries(imud_ipc PUBLIC ${CMAKE_DL_LIBS})
# It defines the library's own function names at global scope: kept out of unity batches.
set_source_files_properties(mosquitto_loader.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
