#include "stylewalk/io/Image.hpp"

#include <algorithm>
#include <stdexcept>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#include <stb/stb_image.h>

#include "stylewalk/io/Config.hpp"

namespace stylewalk::io {

Image readPng(const std::filesystem::path& file) {
  int w = 0, h = 0, channels = 0;
  unsigned char* data = stbi_load(file.c_str(), &w, &h, &channels, 3);
  if (!data) throw InputError(file.string() + ": not a readable PNG image");
  Image img{w, h, std::vector<std::uint8_t>(data, data + 3 * w * h)};
  stbi_image_free(data);
  return img;
}

void writePng(const std::filesystem::path& file, const Image& img) {
  std::filesystem::path tmp = file;
  tmp += ".tmp";
  if (!stbi_write_png(tmp.c_str(), img.width, img.height, 3, img.rgb.data(), 3 * img.width)) {
    throw std::runtime_error("cannot write " + tmp.string());
  }
  std::filesystem::rename(tmp, file);
}

Image downscale(const Image& img, int f) {
  Image out{img.width / f, img.height / f, {}};
  out.rgb.resize(3 * out.width * out.height);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < 3; ++c) {
        int sum = 0;
        for (int dy = 0; dy < f; ++dy)
          for (int dx = 0; dx < f; ++dx) sum += img.rgb[3 * ((y * f + dy) * img.width + x * f + dx) + c];
        out.rgb[3 * (y * out.width + x) + c] = static_cast<std::uint8_t>(sum / (f * f));
      }
  return out;
}

Image contactSheet(const std::vector<Image>& tiles, int cols) {
  if (tiles.empty()) throw std::invalid_argument("contactSheet: no images");
  const int w = tiles[0].width, h = tiles[0].height, gap = 4;
  const int rows = (static_cast<int>(tiles.size()) + cols - 1) / cols;
  Image out{cols * w + (cols + 1) * gap, rows * h + (rows + 1) * gap, {}};
  out.rgb.assign(3 * out.width * out.height, 255);
  for (size_t i = 0; i < tiles.size(); ++i) {
    const int ox = gap + static_cast<int>(i % cols) * (w + gap), oy = gap + static_cast<int>(i / cols) * (h + gap);
    for (int y = 0; y < h; ++y)
      std::copy_n(tiles[i].rgb.begin() + 3 * y * w, 3 * w, out.rgb.begin() + 3 * ((oy + y) * out.width + ox));
  }
  return out;
}

}  // namespace stylewalk::io
