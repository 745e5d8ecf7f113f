# imuctl: one file per subcommand (see commands.hpp), all compiled into one binary.
file(GLOB IMUCTL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(imuctl ${IMUCTL_SOURCES})
target_include_directories(imuctl PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(imuctl PRIVATE imud_estimator imud_devices imud_ipc CLI11::CLI11 PkgConfig::TOMLPP
                      nlohmann_json::nlohmann_json Eigen3::Eigen Threads::Threads PkgConfig::SYSTEMD)
target_compile_definitions(imuctl PRIVATE IMUD_VERSION="${PROJECT_VERSION}")
install(TARGETS imuctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
