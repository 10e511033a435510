# Morphology (data, JSON, presets, URDF): no Simbody.
# The presets under presets/ are embedded into the library at configure time, so the
# files shipped and the compiled-in presets are the same text.
set(WALKER_PRESETS mammal arachnid)
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/presets_embedded.cpp)
set(_content "// Generated from model/presets/*.json by model/CMakeLists.txt. Do not edit.\n#include <string>\n#include <utility>\n#include <vector>\nnamespace walker::model::detail {\nconst std::vector<std::pair<std::string, std::string>>& embeddedPresets() {\n  static const std::vector<std::pair<std::string, std::string>> presets = {\n")
foreach(p ${WALKER_PRESETS})
  set(_file ${CMAKE_CURRENT_SOURCE_DIR}/presets/${p}.json)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_file})
  file(READ ${_file} _json)
  string(APPEND _content "    {\"${p}\", R\"WALKERJSON(${_json})WALKERJSON\"},\n")
endforeach()
string(APPEND _content "  };\n  return presets;\n}\n}  // namespace walker::model::detail\n")
file(GENERATE OUTPUT ${_gen} CONTENT "${_content}")

add_library(walker_morphology STATIC morphology.cpp urdf.cpp ${_gen})
target_include_directories(walker_morphology PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(walker_morphology PUBLIC nlohmann_json::nlohmann_json Eigen3::Eigen)

# The Simbody model built from a morphology.
add_library(walker_model STATIC walker_model.cpp)
target_link_libraries(walker_model PUBLIC walker_morphology walker_simbody Eigen3::Eigen)
target_precompile_headers(walker_model PUBLIC <Simbody.h>)
