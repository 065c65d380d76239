# What the programs share (common/progress.h, common/program.h).
add_subdirectory(common)

# The programs: one folder each.
add_subdirectory(gardner-bench)
add_subdirectory(gardner-composite)
add_subdirectory(gardner-aa)
add_subdirectory(gardner-povray)
# Development tools: built, not installed.

# The Slurm front end: a script, installed beside the compositor it runs.
install(PROGRAMS gardner-slurm DESTINATION bin)

# The programs' man pages, from their --help.
add_subdirectory(man)
