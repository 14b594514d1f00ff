# The wormtune command-line tool: main.cc plus one cmd_<name>.cc per subcommand.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(wormtune ${cli_sources})
target_link_libraries(wormtune PRIVATE wormtune_io wormtune_optim CLI11::CLI11)
target_compile_definitions(wormtune PRIVATE WORMTUNE_VERSION="${PROJECT_VERSION}")
