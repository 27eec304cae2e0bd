#include "render/atlas.hpp"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace wmsim::render {
namespace {

// Printable ASCII, Latin-1, and a few typographic signs the legend uses.
constexpr char32_t kExtraCodePoints[] = {0x2013, 0x2014, 0x2022, 0x2026, 0x2192, 0x03C3, 0x0394, 0x2248};
constexpr int kAsciiCount = 126 - 32 + 1;
constexpr int kLatin1Count = 255 - 160 + 1;
constexpr int kCodePointCount = kAsciiCount + kLatin1Count + static_cast<int>(std::size(kExtraCodePoints));
constexpr int kPadding = 1;  // texels between rectangles, so linear filtering never bleeds
constexpr int kDiscCount = 16;

char32_t code_point_at(int index) {
  if (index < kAsciiCount) return static_cast<char32_t>(32 + index);
  index -= kAsciiCount;
  if (index < kLatin1Count) return static_cast<char32_t>(160 + index);
  return kExtraCodePoints[index - kLatin1Count];
}

int index_of(char32_t cp) {
  if (cp >= 32 && cp <= 126) return static_cast<int>(cp - 32);
  if (cp >= 160 && cp <= 255) return kAsciiCount + static_cast<int>(cp - 160);
  for (int k = 0; k < static_cast<int>(std::size(kExtraCodePoints)); ++k)
    if (kExtraCodePoints[k] == cp) return kAsciiCount + kLatin1Count + k;
  return -1;
}

}  // namespace

struct Atlas::FtState {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  ~FtState() {
    if (face) FT_Done_Face(face);
    if (library) FT_Done_FreeType(library);
  }
};

Atlas::Atlas(const std::string& font_path)
    : ft_(std::make_unique<FtState>()), pixels_(std::size_t{kWidth} * kHeight, 0) {
  if (FT_Init_FreeType(&ft_->library) != 0) throw std::runtime_error("FreeType: cannot initialise the library");
  if (FT_New_Face(ft_->library, font_path.c_str(), 0, &ft_->face) != 0)
    throw std::runtime_error(font_path + ": cannot load the font (install fonts-dejavu-core)");

  allocate(4, 4, &opaque_);
  for (int y = 0; y < opaque_.h; ++y)
    for (int x = 0; x < opaque_.w; ++x) pixels_[std::size_t(opaque_.y + y) * kWidth + opaque_.x + x] = 255;

  // Disc sprites of radius 0.5 .. 8 px, coverage from 8 x 8 samples per texel.
  for (int i = 0; i < kDiscCount; ++i) {
    const double r = 0.5 * (i + 1);
    const int size = 2 * static_cast<int>(std::ceil(r)) + 2;
    AtlasRect rect;
    allocate(size, size, &rect);
    const double c = 0.5 * size;
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        int inside = 0;
        for (int sy = 0; sy < 8; ++sy)
          for (int sx = 0; sx < 8; ++sx) {
            const double px = x + (sx + 0.5) / 8.0 - c, py = y + (sy + 0.5) / 8.0 - c;
            inside += px * px + py * py <= r * r;
          }
        pixels_[std::size_t(rect.y + y) * kWidth + rect.x + x] = static_cast<std::uint8_t>((inside * 255 + 32) / 64);
      }
    discs_.push_back(rect);
  }
}

Atlas::~Atlas() = default;

bool Atlas::allocate(int w, int h, AtlasRect* out) {
  if (w > kWidth - kPadding) return false;
  if (shelf_x_ + w + kPadding > kWidth) {
    shelf_y_ += shelf_h_ + kPadding;
    shelf_x_ = 0;
    shelf_h_ = 0;
  }
  if (shelf_y_ + h + kPadding > kHeight) return false;
  *out = {shelf_x_ + kPadding, shelf_y_ + kPadding, w, h};
  shelf_x_ += w + kPadding;
  shelf_h_ = std::max(shelf_h_, h);
  changed_ = true;
  return true;
}

int Atlas::face_for_size(float size_px) {
  const int px = std::clamp(static_cast<int>(std::lround(size_px)), 4, 256);
  for (int i = 0; i < static_cast<int>(faces_.size()); ++i)
    if (faces_[i].pixel_size == px) return i;

  // Rasterize the whole set, undoing the allocation when it does not fit.
  const int save_x = shelf_x_, save_y = shelf_y_, save_h = shelf_h_;
  Face f;
  f.pixel_size = px;
  FT_Face face = ft_->face;
  FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(px));
  f.glyphs.resize(kCodePointCount);
  bool fits = true;
  for (int k = 0; k < kCodePointCount && fits; ++k) {
    Glyph& g = f.glyphs[k];
    if (FT_Load_Char(face, code_point_at(k), FT_LOAD_RENDER | FT_LOAD_TARGET_LIGHT) != 0) continue;
    const FT_GlyphSlot slot = face->glyph;
    const FT_Bitmap& bm = slot->bitmap;
    g.left = slot->bitmap_left;
    g.top = slot->bitmap_top;
    g.advance = static_cast<float>(slot->advance.x) / 64.0f;
    if (bm.width == 0 || bm.rows == 0 || bm.pixel_mode != FT_PIXEL_MODE_GRAY) continue;
    if (!allocate(static_cast<int>(bm.width), static_cast<int>(bm.rows), &g.rect)) {
      fits = false;
      break;
    }
    for (unsigned y = 0; y < bm.rows; ++y)
      std::copy_n(bm.buffer + static_cast<std::ptrdiff_t>(y) * bm.pitch, bm.width,
                  pixels_.begin() + static_cast<std::ptrdiff_t>(g.rect.y + static_cast<int>(y)) * kWidth + g.rect.x);
  }
  if (!fits) {
    shelf_x_ = save_x;
    shelf_y_ = save_y;
    shelf_h_ = save_h;
    if (faces_.empty()) throw std::runtime_error("font atlas: a " + std::to_string(px) + " px face does not fit");
    int best = 0;
    for (int i = 1; i < static_cast<int>(faces_.size()); ++i)
      if (std::abs(faces_[i].pixel_size - px) < std::abs(faces_[best].pixel_size - px)) best = i;
    return best;
  }
  faces_.push_back(std::move(f));
  return static_cast<int>(faces_.size()) - 1;
}

const Glyph& Atlas::glyph(int face, char32_t code_point) const {
  int k = index_of(code_point);
  if (k < 0) k = index_of(U'?');
  return faces_[face].glyphs[k];
}

AtlasRect Atlas::disc(float radius_px, float* sprite_radius_px) const {
  const int i = std::clamp(static_cast<int>(std::lround(2.0f * radius_px)) - 1, 0, kDiscCount - 1);
  if (sprite_radius_px) *sprite_radius_px = 0.5f * static_cast<float>(i + 1);
  return discs_[i];
}

bool Atlas::take_changed() {
  const bool c = changed_;
  changed_ = false;
  return c;
}

char32_t Atlas::next_code_point(const char* s, std::size_t n, std::size_t& i) {
  const auto b0 = static_cast<unsigned char>(s[i++]);
  if (b0 < 0x80) return b0;
  int extra = 0;
  char32_t cp = 0;
  if ((b0 & 0xE0) == 0xC0) {
    extra = 1;
    cp = b0 & 0x1F;
  } else if ((b0 & 0xF0) == 0xE0) {
    extra = 2;
    cp = b0 & 0x0F;
  } else if ((b0 & 0xF8) == 0xF0) {
    extra = 3;
    cp = b0 & 0x07;
  } else
    return 0xFFFD;
  for (int k = 0; k < extra; ++k) {
    if (i >= n || (static_cast<unsigned char>(s[i]) & 0xC0) != 0x80) return 0xFFFD;
    cp = (cp << 6) | (static_cast<unsigned char>(s[i++]) & 0x3F);
  }
  return cp;
}

}  // namespace wmsim::render
