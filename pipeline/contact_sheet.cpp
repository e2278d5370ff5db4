// Tiles are box-filtered down from the written PNGs; labels are stb_easy_font's quads, filled.
#include "pipeline/contact_sheet.hpp"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"  // the header's other static helpers
#include <stb_easy_font.h>
#pragma GCC diagnostic pop

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <vector>

#include "pipeline/input_error.hpp"
#include "pipeline/output_files.hpp"
#include "render/image.hpp"

namespace meniscus::pipeline {
namespace {

constexpr int kTileWidth = 240, kMaxTiles = 24, kColumns = 6;

render::Image read_png(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), {});
  return render::decode_png(bytes);
}

// The image scaled to `w` x `h` by averaging the source pixels under each target pixel.
render::Image shrink(const render::Image& src, int w, int h) {
  render::Image out(w, h);
  for (int y = 0; y < h; ++y) {
    const int y0 = y * src.height / h, y1 = std::max(y0 + 1, (y + 1) * src.height / h);
    for (int x = 0; x < w; ++x) {
      const int x0 = x * src.width / w, x1 = std::max(x0 + 1, (x + 1) * src.width / w);
      for (int c = 0; c < 3; ++c) {
        int sum = 0;
        for (int sy = y0; sy < y1; ++sy) {
          for (int sx = x0; sx < x1; ++sx) sum += src.rgb[(static_cast<size_t>(sy) * src.width + sx) * 3 + c];
        }
        out.rgb[(static_cast<size_t>(y) * w + x) * 3 + c] = static_cast<std::uint8_t>(sum / ((y1 - y0) * (x1 - x0)));
      }
    }
  }
  return out;
}

void fill(render::Image& img, int x0, int y0, int x1, int y1, std::uint8_t value) {
  for (int y = std::max(0, y0); y < std::min(img.height, y1); ++y) {
    for (int x = std::max(0, x0); x < std::min(img.width, x1); ++x) {
      for (int c = 0; c < 3; ++c) img.rgb[(static_cast<size_t>(y) * img.width + x) * 3 + c] = value;
    }
  }
}

// White text at (x, y), `scale` times stb_easy_font's 6-pixel-high glyphs.
void label(render::Image& img, int x, int y, const std::string& text, int scale) {
  std::vector<char> buffer(text.size() * 270 + 64);  // about 270 bytes per character at most
  const int quads = stb_easy_font_print(0, 0, const_cast<char*>(text.c_str()), nullptr, buffer.data(),
                                        static_cast<int>(buffer.size()));
  const auto* v = reinterpret_cast<const float*>(buffer.data());  // x y z and 4 colour bytes per vertex
  for (int q = 0; q < quads; ++q) {
    const float* a = v + q * 16;  // four vertices of 4 floats; corners 0 and 2 are opposite
    fill(img, x + static_cast<int>(a[0] * scale), y + static_cast<int>(a[1] * scale), x + static_cast<int>(a[8] * scale),
         y + static_cast<int>(a[9] * scale), 255);
  }
}

}  // namespace

std::filesystem::path write_contact_sheet(const std::filesystem::path& out, const SceneDesc& scene, int first, int last) {
  const std::filesystem::path folder = std::filesystem::exists(out / "preview") ? out / "preview" : out / "render";
  std::vector<int> frames;
  for (int f = first; f <= last; ++f) {
    if (std::filesystem::exists(folder / frame_file_name("frame_", f, ".png"))) frames.push_back(f);
  }
  if (frames.empty()) {
    throw InputError((folder / frame_file_name("frame_", first, ".png")).string() +
                     ": no frame images for the contact sheet (preview or render)");
  }
  const size_t every = (frames.size() + kMaxTiles - 1) / kMaxTiles;
  std::vector<int> picked;
  for (size_t i = 0; i < frames.size(); i += every) picked.push_back(frames[i]);
  const render::Image probe = read_png(folder / frame_file_name("frame_", picked[0], ".png"));
  const int tw = kTileWidth, th = std::max(1, probe.height * tw / std::max(1, probe.width)), band = 18, gap = 4;
  const int columns = std::min<int>(kColumns, static_cast<int>(picked.size()));
  const int rows = (static_cast<int>(picked.size()) + columns - 1) / columns;
  render::Image sheet(columns * (tw + gap) + gap, rows * (th + band + gap) + gap);
  fill(sheet, 0, 0, sheet.width, sheet.height, 40);
  for (size_t i = 0; i < picked.size(); ++i) {
    const int x = gap + static_cast<int>(i % columns) * (tw + gap), y = gap + static_cast<int>(i / columns) * (th + band + gap);
    const render::Image tile = shrink(read_png(folder / frame_file_name("frame_", picked[i], ".png")), tw, th);
    for (int r = 0; r < th; ++r) {
      std::copy_n(tile.rgb.begin() + static_cast<size_t>(r) * tw * 3, tw * 3,
                  sheet.rgb.begin() + ((static_cast<size_t>(y) + r) * sheet.width + x) * 3);
    }
    char text[64];
    std::snprintf(text, sizeof text, "frame %d  t = %.3f s", picked[i], picked[i] / scene.time.fps);
    label(sheet, x + 4, y + th + 3, text, 2);
  }
  const auto path = out / "contact_sheet.png";
  write_file_atomic(path, render::encode_png(sheet));
  return path;
}

}  // namespace meniscus::pipeline
