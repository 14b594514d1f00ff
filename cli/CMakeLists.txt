# the wormtune command-line tool
