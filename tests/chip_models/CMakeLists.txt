# imud_chip_models: register-level chip models (no GoogleTest), used by the chip driver tests and
# by the programs that play chips in the emulated-kernel tier. Each model is one .cpp here.
file(GLOB CHIP_MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(CHIP_MODEL_SOURCES)
  add_library(imud_chip_models STATIC ${CHIP_MODEL_SOURCES})
  target_include_directories(imud_chip_models PUBLIC ${CMAKE_SOURCE_DIR})
  target_link_libraries(imud_chip_models PUBLIC imud_devices)
  # Each model names its chip's registers in file-local constants: no unity batches here.
  set_target_properties(imud_chip_models PROPERTIES UNITY_BUILD OFF)
else()
  add_library(imud_chip_models INTERFACE)
  target_include_directories(imud_chip_models INTERFACE ${CMAKE_SOURCE_DIR})
  target_link_libraries(imud_chip_models INTERFACE imud_devices)
endif()
