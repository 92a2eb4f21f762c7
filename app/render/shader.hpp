// GLSL programs from the shaders compiled into the binary (shaders/*.vert,
// shaders/*.frag, embedded by app/CMakeLists.txt).
#pragma once

#include <string_view>

#include "render/gl_api.hpp"

namespace granular::render {

// Links shaders/<vertex>.vert with shaders/<fragment>.frag; throws GraphicsError
// with the compiler's log.
GLuint build_program(const GlApi& gl, std::string_view vertex, std::string_view fragment);

}  // namespace granular::render
