# cmake --install build --prefix P: the CLI, the libraries with their headers, a CMake
# package (find_package(wormtune CONFIG) -> wormtune::core, wormtune::io, wormtune::optim),
# and under share/wormtune/ the plot scripts (where the installed CLI looks for them) and
# the shipped configs.
include(CMakePackageConfigHelpers)
set(wormtune_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/wormtune)

install(TARGETS wormtune RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS wormtune_core wormtune_io wormtune_optim EXPORT wormtuneTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY lib/wormtune lib/io DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")
install(DIRECTORY optim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(EXPORT wormtuneTargets NAMESPACE wormtune:: DESTINATION ${wormtune_cmake_dir})
if(WORMTUNE_PAGMO_BUILT)
  set(WORMTUNE_PAGMO_BUILT_CONFIG TRUE)
else()
  set(WORMTUNE_PAGMO_BUILT_CONFIG FALSE)
endif()
if(MPI_CXX_FOUND)
  set(WORMTUNE_MPI_BUILT_CONFIG TRUE)
else()
  set(WORMTUNE_MPI_BUILT_CONFIG FALSE)
endif()
configure_package_config_file(cmake/wormtuneConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/wormtuneConfig.cmake
                              INSTALL_DESTINATION ${wormtune_cmake_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/wormtuneConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/wormtuneConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/wormtuneConfigVersion.cmake
        DESTINATION ${wormtune_cmake_dir})

install(DIRECTORY scripts/ DESTINATION ${CMAKE_INSTALL_DATADIR}/wormtune/scripts
        FILES_MATCHING PATTERN "plot_*.py" PATTERN "animate_run.py" PATTERN "pipe_profile.py")
install(DIRECTORY configs DESTINATION ${CMAKE_INSTALL_DATADIR}/wormtune)
