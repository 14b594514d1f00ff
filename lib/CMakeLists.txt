# wormtune_core: the simulation core (no files, no CLI, no optimisers).
file(GLOB core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/wormtune/*.cc)
add_library(wormtune_core ${core_sources})
target_include_directories(wormtune_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(wormtune_core PROPERTIES EXPORT_NAME core)
target_link_libraries(wormtune_core PUBLIC Eigen3::Eigen yaml-cpp)
# glibc's libmvec (its AVX2 acos needs glibc 2.35) evaluates the segment laws four at a time
# (segment_batch.cc); without it they are evaluated one by one.
include(CheckLibraryExists)
check_library_exists(mvec _ZGVdN4v_acos "" WORMTUNE_HAVE_LIBMVEC)
if(WORMTUNE_HAVE_LIBMVEC)
  target_link_libraries(wormtune_core PUBLIC mvec)
  target_compile_definitions(wormtune_core PRIVATE WORMTUNE_HAVE_LIBMVEC)
endif()

# wormtune_io: result files (JSON summary, CSV series, atomic writes).
file(GLOB io_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cc)
if(io_sources)
  add_library(wormtune_io ${io_sources})
  target_include_directories(wormtune_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_target_properties(wormtune_io PROPERTIES EXPORT_NAME io)
  target_link_libraries(wormtune_io PUBLIC wormtune_core nlohmann_json::nlohmann_json)
  target_compile_definitions(wormtune_io PRIVATE WORMTUNE_VERSION="${PROJECT_VERSION}")
endif()
