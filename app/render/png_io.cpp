#include "render/png_io.hpp"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string_view>
#include <vector>

#include "granular/atomic_file.hpp"
#include "granular/error.hpp"

namespace granular::render {

void write_png(const std::string& path, const Image& image) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  // Encoded in memory, then written whole or not at all (atomic_file.hpp): Ctrl-C
  // or a full disk used to leave a truncated picture under its final name.
  // One encode into a buffer of the largest size a PNG of it can have
  // (png_image_write_get_memory_size would compress it twice).
  std::vector<unsigned char> bytes(PNG_IMAGE_PNG_SIZE_MAX(png));
  png_alloc_size_t size = bytes.size();
  const bool ok =
      png_image_write_to_memory(&png, bytes.data(), &size, 0, image.rgb.data(), image.width * 3, nullptr) != 0;
  if (!ok) {
    const std::string why = png.message;
    png_image_free(&png);
    throw Error(ErrorKind::Output, "cannot write '" + path + "': " + why);
  }
  write_file_atomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), size),
                        "choose an --out folder you may write to, or free some disk space");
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
