#include "render/png_io.hpp"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "granular/error.hpp"

namespace granular::render {

void write_png(const std::string& path, const Image& image) {
  // Open the file ourselves: libpng's message for a failed fopen drops errno.
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f)
    throw Error(ErrorKind::Output, "cannot write " + path + ": " + std::strerror(errno) +
                                       " (choose an --out folder you may write to)");
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  const int ok = png_image_write_to_stdio(&png, f, 0, image.rgb.data(), image.width * 3, nullptr);
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed) {
    const std::string why = ok ? std::strerror(errno) : png.message;
    png_image_free(&png);
    std::remove(path.c_str());
    throw Error(ErrorKind::Output, "cannot write " + path + ": " + why + " (is the disk full?)");
  }
}

Image read_png(const std::string& path) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str()))
    throw Error(ErrorKind::Input, "cannot read " + path + ": " + png.message);
  png.format = PNG_FORMAT_RGB;
  Image img;
  img.width = static_cast<int>(png.width);
  img.height = static_cast<int>(png.height);
  img.rgb.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, img.rgb.data(), img.width * 3, nullptr)) {
    const std::string why = png.message;
    png_image_free(&png);
    throw Error(ErrorKind::Input, "cannot read " + path + ": " + why);
  }
  return img;
}

}  // namespace granular::render
