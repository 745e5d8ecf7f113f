# imud_devices: the device backends and the common sample queue.
# One folder per backend (devices/<name>/); the glob picks every .cpp up, so adding a backend
# means adding its folder and one line in registry.cpp.
file(GLOB IMUD_DEVICES_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/*/*/*.cpp)

add_library(imud_devices STATIC ${IMUD_DEVICES_SOURCES})
# Includes are from the repo root ("devices/sample.hpp").
target_include_directories(imud_devices PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(imud_devices PUBLIC Threads::Threads nlohmann_json::nlohmann_json
                      PRIVATE PkgConfig::GPIODCXX PkgConfig::HIDAPI PkgConfig::LIBUSB PkgConfig::ZLIB)
# Unity builds (tools/test.sh): look-alike chips (AK8963 / AK09916, MPU / ICM-20948) name their
# registers alike in file-local constants, so these two are compiled on their own.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/chips/invensense/ak8963.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/chips/invensense/inv_mpu_core.cpp
                            PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
