#pragma once
// One 8-bit coverage texture holding everything the mesh backends draw: an opaque block (sampled
// by untextured shapes, so a whole frame is one draw call), antialiased disc sprites for particle
// dots, and the glyphs of a TrueType face rasterized by FreeType once per pixel size. Its size is
// fixed, so texture coordinates handed out never move.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace wmsim::render {

inline constexpr const char* kDefaultFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

// A rectangle of the atlas, in texels.
struct AtlasRect {
  int x = 0, y = 0, w = 0, h = 0;
};

struct Glyph {
  AtlasRect rect;        ///< coverage bitmap; w or h 0 for blank glyphs (space)
  int left = 0;          ///< px from the pen position to the bitmap's left edge
  int top = 0;           ///< px from the baseline up to the bitmap's top edge
  float advance = 0.0f;  ///< px the pen moves on
};

class Atlas {
 public:
  static constexpr int kWidth = 1024;
  static constexpr int kHeight = 2048;

  // Loads the face; throws std::runtime_error naming the file when FreeType cannot open it.
  explicit Atlas(const std::string& font_path = kDefaultFontPath);
  ~Atlas();
  Atlas(const Atlas&) = delete;
  Atlas& operator=(const Atlas&) = delete;

  // The glyph set for a size (rounded to whole pixels, 4 to 256), rasterized on first use. When
  // the atlas is full the nearest size already there is used instead.
  int face_for_size(float size_px);
  int face_pixel_size(int face) const { return faces_[face].pixel_size; }
  // The glyph of a code point, or of '?' when the set does not hold it.
  const Glyph& glyph(int face, char32_t code_point) const;

  // An opaque texel block: its centre is sampled by untextured shapes.
  AtlasRect opaque_block() const { return opaque_; }
  // The disc sprite whose radius is nearest radius_px (0.5 to 8 px), and that radius.
  AtlasRect disc(float radius_px, float* sprite_radius_px) const;

  const std::uint8_t* pixels() const { return pixels_.data(); }
  // True once after the texels changed (the GL texture must be uploaded again).
  bool take_changed();

  // Decodes the next code point of UTF-8 text at i (advancing i); malformed bytes give U+FFFD.
  static char32_t next_code_point(const char* s, std::size_t n, std::size_t& i);

 private:
  struct Face {
    int pixel_size = 0;
    std::vector<Glyph> glyphs;  ///< one per entry of the code point list
  };
  bool allocate(int w, int h, AtlasRect* out);
  struct FtState;

  std::unique_ptr<FtState> ft_;
  std::vector<std::uint8_t> pixels_;
  int shelf_x_ = 0, shelf_y_ = 0, shelf_h_ = 0;
  AtlasRect opaque_;
  std::vector<AtlasRect> discs_;  ///< radius (i + 1) / 2 px
  std::vector<Face> faces_;
  bool changed_ = true;
};

}  // namespace wmsim::render
