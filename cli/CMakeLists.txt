# The wormtune command-line tool: main.cc plus one cmd_<name>.cc per subcommand.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(wormtune ${cli_sources})
target_link_libraries(wormtune PRIVATE wormtune_io wormtune_optim CLI11::CLI11)
target_compile_definitions(wormtune PRIVATE WORMTUNE_VERSION="${PROJECT_VERSION}")
# Where the CLI finds its plot scripts: installed, relative to its own directory; else the
# source tree it was built from (cli/plot_script.cc).
file(RELATIVE_PATH scripts_from_bindir ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/wormtune/scripts)
set_property(SOURCE plot_script.cc APPEND PROPERTY COMPILE_DEFINITIONS
             WORMTUNE_SCRIPTS_FROM_BINDIR="${scripts_from_bindir}"
             WORMTUNE_SOURCE_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
