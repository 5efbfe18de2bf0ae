#include "engine/render/png_writer.hpp"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace heritage::render {

common::Status write_png_rgba8(const std::string& path, int width_px, int height_px,
                               const std::vector<std::uint8_t>& rgba) {
  CHECK_GT(width_px, 0);
  CHECK_GT(height_px, 0);
  CHECK_EQ(rgba.size(), static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px) * 4);
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width_px);
  image.height = static_cast<png_uint_32>(height_px);
  image.format = PNG_FORMAT_RGBA;
  const std::string temp = path + ".partial";
  const int ok = png_image_write_to_file(&image, temp.c_str(), 0, rgba.data(), width_px * 4, nullptr);
  if (!ok) {
    std::string why = image.message[0] ? image.message : "libpng write failed";
    png_image_free(&image);
    std::error_code ec;
    std::filesystem::remove(temp, ec);
    return common::failure(path, "", why);
  }
  std::error_code ec;
  std::filesystem::rename(temp, path, ec);
  if (ec) {
    std::filesystem::remove(temp, ec);
    return common::failure(path, "", "cannot rename the written PNG into place: " + ec.message());
  }
  return {};
}

common::Result<PngImage> read_png_rgba8(const std::string& path) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str()))
    return common::failure(path, "", image.message[0] ? image.message : "not a readable PNG");
  image.format = PNG_FORMAT_RGBA;
  PngImage out;
  out.width_px = static_cast<int>(image.width);
  out.height_px = static_cast<int>(image.height);
  out.rgba.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, out.rgba.data(), 0, nullptr)) {
    std::string why = image.message[0] ? image.message : "PNG decode failed";
    png_image_free(&image);
    return common::failure(path, "", why);
  }
  return out;
}

}  // namespace heritage::render
