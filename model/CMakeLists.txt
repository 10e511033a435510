# Morphology and robot descriptions (data, JSON, presets, URDF export and import): no Simbody.
# The presets under presets/ are embedded into the library at configure time, so the
# files shipped and the compiled-in presets are the same text.
include(${PROJECT_SOURCE_DIR}/cmake/Embed.cmake)
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/presets_embedded.cpp)
walker_embed_json(${_gen} walker::model::detail embeddedPresets
                  ${CMAKE_CURRENT_SOURCE_DIR}/presets mammal arachnid)

add_library(walker_morphology STATIC morphology.cpp morphology_read.cpp morphology_validate.cpp
            morphology_write.cpp presets.cpp leg_count.cpp json_model.cpp robot.cpp
            robot_file.cpp walker_robot.cpp urdf.cpp urdf_import.cpp urdf_import_checks.cpp
            urdf_import_build.cpp gait_geometry.cpp
            reconfigure.cpp
            ${_gen})
walker_layer(walker_morphology model)
walker_unity(walker_morphology)
walker_export(walker_morphology morphology)
# gait_geometry.cpp fills the crawl gait's GaitGeometry (controller/gait.hpp).
target_link_libraries(walker_morphology PUBLIC walker_controller walker_core
                      nlohmann_json::nlohmann_json Eigen3::Eigen walker_io
                      PRIVATE urdfdom::urdfdom_model)

# The Simbody model built from a morphology (model/simbody/): a legged System (system/).
add_library(walker_model STATIC simbody/walker_model.cpp)
walker_layer(walker_model model/simbody)
target_link_libraries(walker_model PUBLIC walker_morphology walker_system Eigen3::Eigen)
# The PCH is the tree's own: the targets here that include Simbody reuse it (REUSE_FROM; the
# tests have their own, tests/CMakeLists.txt), and the installed package does not carry it.
target_precompile_headers(walker_model PUBLIC "$<BUILD_INTERFACE:<Simbody.h$<ANGLE-R>>")
walker_export(walker_model model)
