# wormtune_core: the simulation core (no files, no CLI, no optimisers).
file(GLOB core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/wormtune/*.cc)
add_library(wormtune_core ${core_sources})
target_include_directories(wormtune_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# libmvec (glibc) for the segment laws four at a time (segment_batch.cc).
target_link_libraries(wormtune_core PUBLIC Eigen3::Eigen yaml-cpp mvec)

# wormtune_io: result files (JSON summary, CSV series, atomic writes).
file(GLOB io_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cc)
if(io_sources)
  add_library(wormtune_io ${io_sources})
  target_include_directories(wormtune_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(wormtune_io PUBLIC wormtune_core nlohmann_json::nlohmann_json)
  target_compile_definitions(wormtune_io PRIVATE WORMTUNE_VERSION="${PROJECT_VERSION}")
endif()
