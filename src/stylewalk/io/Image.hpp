#pragma once
// RGB images, PNG output (stb_image_write, written atomically) and input (stb_image).
#include <cstdint>
#include <filesystem>
#include <vector>

namespace stylewalk::io {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // row-major, top row first, 3 bytes per pixel
};

void writePng(const std::filesystem::path& file, const Image& img);
Image readPng(const std::filesystem::path& file);  // RGB; throws InputError when unreadable
// Downscales by an integer factor (box filter).
Image downscale(const Image& img, int factor);
// Tiles images of equal size in a grid with `cols` columns (white background).
Image contactSheet(const std::vector<Image>& tiles, int cols);

}  // namespace stylewalk::io
