# LEMON 1.3 does not compile as C++20: its code lives in this C++17 target behind a
# plain interface (min_cost_flow.h).
add_library(bsc_flow STATIC min_cost_flow.cpp)
set_target_properties(bsc_flow PROPERTIES CXX_STANDARD 17 POSITION_INDEPENDENT_CODE ON)
target_include_directories(bsc_flow PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(bsc_flow SYSTEM PRIVATE ${LEMON_INCLUDE_DIRS})
target_link_libraries(bsc_flow PRIVATE ${LEMON_LIBRARIES})
# GCC 12 at -O3 reports LEMON's ArrayMap (default-constructed arcs, in LEMON's headers) as
# maybe used uninitialised once inlined here: a false positive in code that is not ours.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(min_cost_flow.cpp PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")
endif()
