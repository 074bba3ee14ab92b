# LEMON 1.3 does not compile as C++20: its code lives in this C++17 target behind a
# plain interface (min_cost_flow.h).
add_library(bsc_flow STATIC min_cost_flow.cpp)
set_target_properties(bsc_flow PROPERTIES CXX_STANDARD 17 POSITION_INDEPENDENT_CODE ON)
target_include_directories(bsc_flow PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(bsc_flow SYSTEM PRIVATE ${LEMON_INCLUDE_DIRS})
target_link_libraries(bsc_flow PRIVATE ${LEMON_LIBRARIES})
