# The model (docs/model.md): no knowledge of plug-ins, files or command lines.
add_library(gardner STATIC
    gardner/camera.cpp
    gardner/cluster.cpp
    gardner/keyvalues.cpp
    gardner/limb.cpp
    gardner/params.cpp
    gardner/planeview.cpp
    gardner/presets.cpp
    gardner/quadric.cpp
    gardner/shading.cpp
    gardner/skyview.cpp
    gardner/texture.cpp
)
target_include_directories(gardner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gardner PUBLIC glm::glm)
