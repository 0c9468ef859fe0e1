// Parsing "sample:NAME[:NXxNYxNZ][:TYPE]" and its errors.
#include <catch2/catch.hpp>

#include <string>

#include "isokit/error.hpp"
#include "isokit/samples/sample.hpp"

using namespace isokit;

TEST_CASE("sample specs parse", "[samples][spec]") {
    CHECK(is_sample_spec("sample:torus"));
    CHECK(!is_sample_spec("torus.nrrd"));
    CHECK(!is_sample_spec("samples/torus.nrrd"));

    SampleSpec s = parse_sample_spec("sample:sphere");
    CHECK(s.kind == SampleKind::sphere);
    CHECK(s.dims == Dims{0, 0, 0});
    CHECK(!s.type);

    s = parse_sample_spec("sample:torus:128x128x64");
    CHECK(s.kind == SampleKind::torus);
    CHECK(s.dims == Dims{128, 128, 64});

    s = parse_sample_spec("sample:marschner-lobb:41x41x41:u8");
    CHECK(s.kind == SampleKind::marschner_lobb);
    CHECK(s.dims == Dims{41, 41, 41});
    CHECK(s.type == VoxelType::u8);

    s = parse_sample_spec("sample:sphere:i16");
    CHECK(s.type == VoxelType::i16);
    CHECK(s.dims == Dims{0, 0, 0});
    CHECK(sample_name(SampleKind::marschner_lobb) == "marschner-lobb");
}

TEST_CASE("bad sample specs are errors naming the text", "[samples][spec][errors]") {
    struct Bad {
        const char* text;
        const char* says;
    };
    for (const Bad& b :
         {Bad{"sample:cube", "unknown sample 'cube'"}, Bad{"sample:", "unknown sample"},
          Bad{"sample:sphere:0x5x5", "at least 1"}, Bad{"sample:sphere:5x5", "NXxNYxNZ"},
          Bad{"sample:sphere:5x5x5x5", "NXxNYxNZ"}, Bad{"sample:sphere:5x-5x5", "-5"},
          Bad{"sample:sphere:5x5x", "not a whole number"}, Bad{"sample:sphere:5x5x5a", "5a"},
          Bad{"sample:sphere:99999999999999999999999x5x5", "too large"},
          Bad{"sample:sphere:4294967296x4294967296x4294967296", "overflows"}, Bad{"sample:sphere:u9", "u9"},
          Bad{"sample:sphere:8x8x8:f32:u8", "too many"}, Bad{"sample:sphere:u8:8x8x8", "unexpected size"},
          Bad{"sample:sphere:f32:u8", "more than one"}, Bad{"torus", "not a sample spec"}}) {
        INFO(b.text);
        CHECK_THROWS_AS(parse_sample_spec(b.text), Error);
        CHECK_THROWS_WITH(parse_sample_spec(b.text), Catch::Contains(b.text) && Catch::Contains(b.says));
    }
}

TEST_CASE("samples_data_dir names the shipped data directory", "[samples]") {
    CHECK(samples_data_dir() == std::string(ISOKIT_SOURCE_DIR) + "/samples/data");
}
