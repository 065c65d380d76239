add_subdirectory(gardner.imageio)
