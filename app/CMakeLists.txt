# The programs: the command line (app/cli), the renderer and the headless path
# (app/render); the GUI joins here.
#
# granular_render is the one renderer, a static library linked by the `granular`
# executable, the render tests, the benchmark and later the GUI. It loads libOSMesa
# with dlopen and every GL function through the context's GetProcAddress, so it
# links no libGL and no libOSMesa (app/render/gl_api.hpp says why).
find_package(PkgConfig REQUIRED)
pkg_check_modules(GRANULAR_IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(GRANULAR_PNG REQUIRED IMPORTED_TARGET libpng)

# Shaders and colour maps compiled in (engine/cmake/embed_text.cmake): entries are
# named by file name without extension, so vertex and fragment shaders go into
# separate tables.
set(GRANULAR_EMBED_SCRIPT ${PROJECT_SOURCE_DIR}/engine/cmake/embed_text.cmake)
function(granular_embed symbol out glob)
  file(GLOB files CONFIGURE_DEPENDS ${glob})
  list(JOIN files "|" joined)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DOUT=${out} -DSYMBOL=${symbol} "-DFILES=${joined}" -P ${GRANULAR_EMBED_SCRIPT}
    DEPENDS ${files} ${GRANULAR_EMBED_SCRIPT}
    COMMENT "Embedding ${symbol}"
    VERBATIM)
endfunction()
set(GRANULAR_RENDER_EMBEDDED
  ${CMAKE_CURRENT_BINARY_DIR}/render_vertex_shaders.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/render_fragment_shaders.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/render_colormaps.cpp)
granular_embed(kRenderVertexShaders ${CMAKE_CURRENT_BINARY_DIR}/render_vertex_shaders.cpp
  ${PROJECT_SOURCE_DIR}/shaders/*.vert)
granular_embed(kRenderFragmentShaders ${CMAKE_CURRENT_BINARY_DIR}/render_fragment_shaders.cpp
  ${PROJECT_SOURCE_DIR}/shaders/*.frag)
granular_embed(kRenderColormaps ${CMAKE_CURRENT_BINARY_DIR}/render_colormaps.cpp
  ${PROJECT_SOURCE_DIR}/assets/colormaps/*.csv)

file(GLOB GRANULAR_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render/*.cpp)
add_library(granular_render STATIC ${GRANULAR_RENDER_SOURCES} ${GRANULAR_RENDER_EMBEDDED})
target_include_directories(granular_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(granular_render
  PUBLIC granular_engine
  PRIVATE PkgConfig::GRANULAR_IMGUI PkgConfig::GRANULAR_PNG ${CMAKE_DL_LIBS})

file(GLOB GRANULAR_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(granular ${GRANULAR_APP_SOURCES})
target_include_directories(granular PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
find_package(nlohmann_json REQUIRED)  # ensemble.json and the members' results; the GUI's state for tests
target_link_libraries(granular PRIVATE granular_engine granular_render CLI11::CLI11 nlohmann_json::nlohmann_json)

# The GUI: GLFW + Dear ImGui (Debian's libimgui-dev ships its GLFW and OpenGL3
# backends as sources) over the same renderer. GLFW loads libGL at run time and
# ImGui's backend loads its GL entry points itself, so nothing here links libGL.
pkg_check_modules(GRANULAR_GLFW REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(GRANULAR_X11 REQUIRED IMPORTED_TARGET x11)  # a window destroyed from outside (gui/input.cpp)
set(GRANULAR_IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends)
file(GLOB GRANULAR_GUI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gui/*.cpp)
add_library(granular_gui STATIC ${GRANULAR_GUI_SOURCES}
  ${GRANULAR_IMGUI_BACKENDS}/imgui_impl_glfw.cpp
  ${GRANULAR_IMGUI_BACKENDS}/imgui_impl_opengl3.cpp)
target_include_directories(granular_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE /usr/include/imgui/backends)
target_link_libraries(granular_gui PUBLIC granular_render CLI11::CLI11
  PRIVATE PkgConfig::GRANULAR_IMGUI PkgConfig::GRANULAR_GLFW PkgConfig::GRANULAR_X11 tomlplusplus::tomlplusplus
          nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
# The backends are third-party sources: build them without our warnings.
set_source_files_properties(${GRANULAR_IMGUI_BACKENDS}/imgui_impl_glfw.cpp ${GRANULAR_IMGUI_BACKENDS}/imgui_impl_opengl3.cpp
  PROPERTIES COMPILE_OPTIONS "-w")
target_link_libraries(granular PRIVATE granular_gui)
