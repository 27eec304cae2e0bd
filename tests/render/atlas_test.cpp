#include "render/atlas.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace wmsim::render {
namespace {

TEST(Atlas, FacesAreRasterizedOncePerPixelSize) {
  Atlas atlas;
  const int a = atlas.face_for_size(15.0f);
  EXPECT_EQ(atlas.face_for_size(15.2f), a);  // rounds to the same whole size
  const int b = atlas.face_for_size(24.0f);
  EXPECT_NE(a, b);
  EXPECT_EQ(atlas.face_pixel_size(a), 15);
  EXPECT_EQ(atlas.face_pixel_size(b), 24);
}

TEST(Atlas, GlyphsHaveMetricsAndCoverage) {
  Atlas atlas;
  const int f = atlas.face_for_size(20.0f);
  const Glyph& m = atlas.glyph(f, U'M');
  EXPECT_GT(m.rect.w, 5);
  EXPECT_GT(m.rect.h, 10);
  EXPECT_GT(m.advance, 10.0f);
  EXPECT_GT(m.top, 10);  // capitals rise well above the baseline
  // The bitmap holds ink.
  int inked = 0;
  for (int y = 0; y < m.rect.h; ++y)
    for (int x = 0; x < m.rect.w; ++x) inked += atlas.pixels()[(m.rect.y + y) * Atlas::kWidth + m.rect.x + x] > 128;
  EXPECT_GT(inked, m.rect.w * m.rect.h / 5);
  const Glyph& space = atlas.glyph(f, U' ');
  EXPECT_EQ(space.rect.w, 0);
  EXPECT_GT(space.advance, 3.0f);
  // Latin-1 and the extra signs are in the set; anything else draws as '?'.
  EXPECT_GT(atlas.glyph(f, U'\u00e9').rect.w, 0);
  EXPECT_GT(atlas.glyph(f, U'\u2013').rect.w, 0);
  EXPECT_EQ(&atlas.glyph(f, U'\u4e2d'), &atlas.glyph(f, U'?'));
}

TEST(Atlas, OpaqueBlockAndDiscSprites) {
  Atlas atlas;
  const AtlasRect o = atlas.opaque_block();
  for (int y = 0; y < o.h; ++y)
    for (int x = 0; x < o.w; ++x) EXPECT_EQ(atlas.pixels()[(o.y + y) * Atlas::kWidth + o.x + x], 255);
  for (const float r : {0.5f, 1.5f, 3.0f, 8.0f}) {
    float sprite_r = 0.0f;
    const AtlasRect d = atlas.disc(r, &sprite_r);
    EXPECT_FLOAT_EQ(sprite_r, r);
    double sum = 0.0;
    for (int y = 0; y < d.h; ++y)
      for (int x = 0; x < d.w; ++x) sum += atlas.pixels()[(d.y + y) * Atlas::kWidth + d.x + x] / 255.0;
    // Coverage adds up to the disc's area, to within the 1/255 quantization of each texel.
    EXPECT_NEAR(sum, 3.14159265 * r * r, 0.02 * r * r + d.w * d.h / 255.0) << "radius " << r;
  }
}

TEST(Atlas, ReportsChangesOnce) {
  Atlas atlas;
  EXPECT_TRUE(atlas.take_changed());
  EXPECT_FALSE(atlas.take_changed());
  atlas.face_for_size(13.0f);
  EXPECT_TRUE(atlas.take_changed());
  atlas.face_for_size(13.0f);
  EXPECT_FALSE(atlas.take_changed());
}

TEST(Atlas, DecodesUtf8) {
  const std::string s = "a\xC3\xA9\xE2\x80\x93\xF0\x9F\x98\x80\xFF";
  std::size_t i = 0;
  EXPECT_EQ(Atlas::next_code_point(s.data(), s.size(), i), U'a');
  EXPECT_EQ(Atlas::next_code_point(s.data(), s.size(), i), U'\u00e9');
  EXPECT_EQ(Atlas::next_code_point(s.data(), s.size(), i), U'\u2013');
  EXPECT_EQ(Atlas::next_code_point(s.data(), s.size(), i), U'\U0001F600');
  EXPECT_EQ(Atlas::next_code_point(s.data(), s.size(), i), 0xFFFDu);
  EXPECT_EQ(i, s.size());
  const std::string cut = "\xE2\x80";  // a sequence cut short
  i = 0;
  EXPECT_EQ(Atlas::next_code_point(cut.data(), cut.size(), i), 0xFFFDu);
}

TEST(Atlas, MissingFontIsAnError) {
  try {
    Atlas atlas("/nonexistent/font.ttf");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/font.ttf"), std::string::npos);
  }
}

}  // namespace
}  // namespace wmsim::render
