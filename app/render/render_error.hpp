// Errors of the drawing side, with the command line's exit code for each
// (the engine's granular::Error covers scenes, input files and outputs).
#pragma once

#include <stdexcept>
#include <string>

namespace granular::render {

// No OSMesa, no OpenGL 3.3 core context, a framebuffer the GL cannot make, a
// shader that does not compile, a missing external tool (ffmpeg).
class GraphicsError : public std::runtime_error {
 public:
  explicit GraphicsError(const std::string& message) : std::runtime_error(message) {}
};

// A picture size of 0 or beyond what the context can draw: bad input, not a
// missing library.
class SizeError : public GraphicsError {
 public:
  using GraphicsError::GraphicsError;
};

}  // namespace granular::render
