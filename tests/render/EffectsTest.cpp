#include <cw/render/Renderer.h>

#include <gtest/gtest.h>

#include "ThrownError.h"

namespace cw::render {
namespace {

using cw::test::thrownMessage;

TEST(Effects, AllAndNone) {
    const Effects all = parseEffects("all");
    EXPECT_EQ(all, Effects{});
    const Effects none = parseEffects("none");
    EXPECT_FALSE(none.shadows || none.ssao || none.sky || none.fog || none.tonemap || none.fxaa || none.legend || none.bloom ||
                 none.textures || none.farField);
    EXPECT_EQ(toString(all), "all");
    EXPECT_EQ(toString(none), "none");
}

TEST(Effects, PlainNamesSwitchOnJustThose) {
    const Effects effects = parseEffects("sky, fog");
    EXPECT_TRUE(effects.sky);
    EXPECT_TRUE(effects.fog);
    EXPECT_FALSE(effects.shadows || effects.ssao || effects.tonemap || effects.fxaa || effects.legend ||
                 effects.bloom || effects.textures || effects.farField);
    EXPECT_EQ(toString(effects), "sky,fog");
}

TEST(Effects, RemovalsStartFromAll) {
    const Effects effects = parseEffects("-fxaa,-legend");
    EXPECT_FALSE(effects.fxaa);
    EXPECT_FALSE(effects.legend);
    EXPECT_TRUE(effects.shadows && effects.ssao && effects.sky && effects.fog && effects.tonemap);
    EXPECT_EQ(toString(parseEffects("none,shadows")), "shadows");
    EXPECT_EQ(toString(parseEffects("all,-ssao")), "shadows,sky,fog,bloom,tonemap,fxaa,legend,textures,farfield");
}

TEST(Effects, BloomAndTexturesAreNamedLikeTheOthers) {
    EXPECT_TRUE(parseEffects("all").bloom);
    EXPECT_TRUE(parseEffects("all").textures);
    EXPECT_FALSE(parseEffects("none").bloom);
    EXPECT_FALSE(parseEffects("none").textures);
    const Effects bloomOnly = parseEffects("bloom");
    EXPECT_TRUE(bloomOnly.bloom);
    EXPECT_FALSE(bloomOnly.textures || bloomOnly.shadows || bloomOnly.tonemap);
    EXPECT_EQ(toString(bloomOnly), "bloom");
    const Effects untextured = parseEffects("-textures");
    EXPECT_FALSE(untextured.textures);
    EXPECT_TRUE(untextured.bloom && untextured.shadows && untextured.fxaa);
    EXPECT_EQ(toString(untextured), "shadows,ssao,sky,fog,bloom,tonemap,fxaa,legend,farfield");
    const Effects nearOnly = parseEffects("-farfield");
    EXPECT_FALSE(nearOnly.farField);
    EXPECT_TRUE(nearOnly.textures);
    EXPECT_EQ(parseEffects(toString(parseEffects("none,textures,bloom"))), parseEffects("bloom,textures"));
}

TEST(Effects, ToStringReadsBack) {
    Effects effects;
    effects.ssao = false;
    effects.legend = false;
    EXPECT_EQ(parseEffects(toString(effects)), effects);
}

TEST(Effects, UnknownWordIsNamed) {
    const std::string error = thrownMessage([] { parseEffects("shadows,glitter"); });
    EXPECT_NE(error.find("'glitter'"), std::string::npos) << error;
    thrownMessage([] { parseEffects(""); });
    thrownMessage([] { parseEffects("shadows,,fog"); });
    SCOPED_TRACE("all only starts a list");
    thrownMessage([] { parseEffects("sky,all"); });
}

}  // namespace
}  // namespace cw::render
