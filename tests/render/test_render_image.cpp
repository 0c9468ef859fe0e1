// Pixels, colours, PNG files, difference images, grids, plots and the report page.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "isokit/error.hpp"
#include "isokit/render/color.hpp"
#include "isokit/render/colormap.hpp"
#include "isokit/render/difference.hpp"
#include "isokit/render/grid.hpp"
#include "isokit/render/image.hpp"
#include "isokit/render/legend.hpp"
#include "isokit/render/report.hpp"
#include "isokit/render/text.hpp"

#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <stb/stb_image.h>
#pragma GCC diagnostic pop

using namespace isokit;
using namespace isokit::render;

namespace {

std::string temp_dir(const std::string& name) {
    const auto dir = std::filesystem::temp_directory_path() / ("isokit_render_" + name);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir.string();
}

bool near(Rgb8 c, int r, int g, int b, int tol) {
    return std::abs(c.r - r) <= tol && std::abs(c.g - g) <= tol && std::abs(c.b - b) <= tol;
}

}  // namespace

TEST_CASE("sRGB encoding follows IEC 61966-2-1") {
    CHECK(to_srgb8({0, 0, 0}) == Rgb8{0, 0, 0});
    CHECK(to_srgb8({1, 1, 1}) == Rgb8{255, 255, 255});
    // linear 0.5 encodes to 0.7354 -> 188; linear 0.2140 is sRGB 0.5 (128 after rounding 127.5).
    CHECK(to_srgb8({0.5f, 0.5f, 0.5f}).r == 188);
    CHECK(srgb_to_linear(0.5f) == Approx(0.21404).epsilon(1e-4));
    for (int v = 0; v < 256; ++v) REQUIRE(to_srgb8(to_linear(Rgb8{std::uint8_t(v), 0, 0})).r == v);
    CHECK(to_srgb8({NAN, 2.0f, -1.0f}) == Rgb8{0, 255, 0});
}

TEST_CASE("colour maps match matplotlib's published viridis and inferno") {
    // matplotlib _viridis_data[0], [128], [255] and _inferno_data[0], [255], times 255; the
    // polynomial fit is within 4/255 of them.
    CHECK(near(colormap(ColorMap::viridis, 0.0), 68, 1, 84, 4));
    CHECK(near(colormap(ColorMap::viridis, 128 / 255.0), 33, 145, 140, 4));
    CHECK(near(colormap(ColorMap::viridis, 1.0), 253, 231, 37, 4));
    CHECK(near(colormap(ColorMap::inferno, 0.0), 0, 0, 4, 4));
    CHECK(near(colormap(ColorMap::inferno, 1.0), 252, 255, 164, 4));
    CHECK(colormap(ColorMap::viridis, -5) == colormap(ColorMap::viridis, 0));
    CHECK(colormap(ColorMap::viridis, NAN) == colormap(ColorMap::viridis, 0));
    // Perceptual maps rise in lightness: the green channel of viridis grows monotonically.
    for (int i = 1; i <= 100; ++i)
        REQUIRE(colormap(ColorMap::viridis, i / 100.0).g >= colormap(ColorMap::viridis, (i - 1) / 100.0).g);
    CHECK(parse_colormap("inferno") == ColorMap::inferno);
    CHECK_THROWS_WITH(parse_colormap("jet"), Catch::Contains("jet"));
}

TEST_CASE("PNG round trip is byte exact and writes are atomic") {
    Image im = make_image(37, 11, {10, 20, 30});
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x)
            set_pixel(im, x, y, {std::uint8_t(x * 7), std::uint8_t(y * 23), std::uint8_t(x ^ y)});
    const std::string dir = temp_dir("png");
    const std::string path = dir + "/a.png";
    write_png(im, path);
    int w = 0, h = 0, n = 0;
    unsigned char* data = stbi_load(path.c_str(), &w, &h, &n, 3);
    REQUIRE(data);
    CHECK(w == 37);
    CHECK(h == 11);
    CHECK(std::vector<std::uint8_t>(data, data + 37 * 11 * 3) == im.rgb);
    stbi_image_free(data);
    // Only the target is left: no temporary beside it.
    CHECK(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator{}) == 1);
    CHECK_THROWS_AS(write_png(im, dir + "/missing/b.png"), Error);
    CHECK_THROWS_AS(write_png(Image{}, dir + "/c.png"), Error);
    CHECK(!std::filesystem::exists(dir + "/c.png"));
    CHECK_THROWS_AS(make_image(-1, 3, {}), Error);
}

TEST_CASE("difference images are black where renders agree") {
    Image a = make_image(20, 10, {100, 100, 100});
    Image b = a;
    DifferenceStats s;
    Image d = difference_image(a, b, 4.0, ColorMap::inferno, &s);
    CHECK(s.differing_pixels == 0);
    CHECK(s.max_delta == 0);
    CHECK(pixel(d, 5, 5) == colormap(ColorMap::inferno, 0));
    set_pixel(b, 3, 4, {100, 140, 90});
    d = difference_image(a, b, 4.0, ColorMap::inferno, &s);
    CHECK(s.differing_pixels == 1);
    CHECK(s.max_delta == 40);
    CHECK(pixel(d, 3, 4) == colormap(ColorMap::inferno, 160 / 255.0));
    CHECK_THROWS_WITH(difference_image(a, make_image(3, 3, {}), 1.0), Catch::Contains("same size"));
}

TEST_CASE("text, legends and grids draw where they should") {
    const Font font = Font::load_default();
    CHECK(font.measure("goss:4:7", 20) > font.measure("goss", 20));
    CHECK(font.measure("", 20) == 0);
    Image im = make_image(200, 40, {255, 255, 255});
    const int w = font.draw(im, 10, 5, "alpha 4", 20, {0, 0, 0});
    std::size_t inked = 0, outside = 0;
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x) {
            const bool ink = pixel(im, x, y) != Rgb8{255, 255, 255};
            inked += ink;
            outside += ink && (x < 9 || x > 10 + w + 1 || y > 5 + font.line_height(20));
        }
    CHECK(inked > 50);
    CHECK(outside == 0);

    const Image picture = make_image(400, 400, {0, 0, 0});
    const Image bar = add_legend(picture, font, ColorMap::viridis, 0, 10, "angular error (deg)", {0, 0, 0});
    REQUIRE(bar.height == 400);
    REQUIRE(bar.width > 400 + font.measure("angular error (deg)", 10));
    // The picture is untouched; the panel shows the top of the map above its bottom.
    int top_y = -1, bottom_y = -1;
    for (int y = 0; y < 400; ++y)
        for (int x = 0; x < bar.width; ++x) {
            if (x < 400) REQUIRE(pixel(bar, x, y) == Rgb8{0, 0, 0});
            if (pixel(bar, x, y) == colormap(ColorMap::viridis, 1.0) && top_y < 0) top_y = y;
            if (pixel(bar, x, y) == colormap(ColorMap::viridis, 0.0)) bottom_y = y;
        }
    CHECK(top_y > 0);
    CHECK(bottom_y > top_y + 150);

    std::vector<GridCell> cells;
    for (int i = 0; i < 3; ++i)
        cells.push_back({make_image(50, 40, {200, 0, 0}), {"filter " + std::to_string(i), "mean 1.0"}});
    GridOptions go;
    go.columns = 2;
    go.padding = 10;
    go.title = "torus";
    const Image g = make_grid(cells, font, go);
    CHECK(g.width == 10 + 2 * 60);
    CHECK(g.height > 10 + 2 * (40 + 10));
    CHECK(pixel(g, 0, 0) == go.background);
    CHECK_THROWS_AS(make_grid(std::vector<GridCell>{}, font), Error);
}

TEST_CASE("the report is plain HTML with its text escaped") {
    CHECK(escape_markup("a<b & 'c' \"d\">") == "a&lt;b &amp; &#39;c&#39; &quot;d&quot;&gt;");
    CHECK(escape_markup("plain") == "plain");
    Report r;
    r.title = "a <b> & c";
    r.sections.push_back(
        {"grid", {"text"}, {{"grid.png", "the \"grid\"", 0}}, {{{"filter", "mean"}, {{"goss", "1.5"}}}}, {}});
    const std::string html = report_html(r);
    CHECK(html.find("a &lt;b&gt; &amp; c") != std::string::npos);
    CHECK(html.find("<img src=\"grid.png\" alt=\"the &quot;grid&quot;\"") != std::string::npos);
    CHECK(html.find("<td>goss</td>") != std::string::npos);
    CHECK(html.find("http") == std::string::npos);
}
