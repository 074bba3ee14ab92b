# `bsc`: every cmd_*.cpp registers one subcommand (see commands.h).
file(GLOB BSC_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(bsc ${BSC_CLI_SOURCES})
target_link_libraries(bsc PRIVATE bsc_pipeline CLI11::CLI11 nlohmann_json::nlohmann_json)
bsc_unity_build(bsc)
bsc_driver_code(bsc)
