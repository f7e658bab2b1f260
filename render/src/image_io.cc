#include "cairn/render/image_io.h"

#include <cairo.h>

#include <cstring>
#include <fstream>
#include <sstream>

namespace cairn::render {

Result<perception::GrayImage> LoadGrayPng(const std::string& path) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    return Error{"cannot read PNG " + path};
  }
  cairo_surface_flush(s);
  perception::GrayImage img;
  img.width = cairo_image_surface_get_width(s);
  img.height = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const auto format = cairo_image_surface_get_format(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  img.data.resize(static_cast<size_t>(img.width) * img.height);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      float v;
      if (format == CAIRO_FORMAT_A8) {
        v = data[y * stride + x];
      } else if (format == CAIRO_FORMAT_A1) {
        v = (data[y * stride + x / 8] >> (x % 8)) & 1 ? 255.0f : 0.0f;
      } else {
        uint32_t px;
        std::memcpy(&px, data + y * stride + 4 * x, 4);
        const float r = (px >> 16) & 0xff, g = (px >> 8) & 0xff, b = px & 0xff;
        v = 0.299f * r + 0.587f * g + 0.114f * b;
      }
      img.data[static_cast<size_t>(y) * img.width + x] = v;
    }
  cairo_surface_destroy(s);
  return img;
}

Status WritePfm(const perception::GrayImage& img, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) {
    return Error{"cannot write " + path};
  }
  out << "Pf\n" << img.width << " " << img.height << "\n-1.0\n";
  for (int y = img.height - 1; y >= 0; --y)
    out.write(reinterpret_cast<const char*>(img.data.data() + static_cast<size_t>(y) * img.width),
              static_cast<std::streamsize>(sizeof(float) * img.width));
  if (!out) return Error{"cannot write " + path};
  return Status();
}

Result<perception::GrayImage> ReadPfm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string magic;
  perception::GrayImage img;
  double scale;
  if (!(in >> magic >> img.width >> img.height >> scale) || magic != "Pf" || scale >= 0 || img.width <= 0 ||
      img.height <= 0) {
    return Error{path + " is not a little-endian gray PFM"};
  }
  in.get();
  img.data.resize(static_cast<size_t>(img.width) * img.height);
  for (int y = img.height - 1; y >= 0; --y)
    in.read(reinterpret_cast<char*>(img.data.data() + static_cast<size_t>(y) * img.width),
            static_cast<std::streamsize>(sizeof(float) * img.width));
  if (!in) {
    return Error{path + " is truncated"};
  }
  return img;
}

}  // namespace cairn::render
