# The programs: one folder each.
add_subdirectory(gardner-bench)
add_subdirectory(gardner-composite)
add_subdirectory(gardner-aa)
