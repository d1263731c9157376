#include <cw/render/Renderer.h>

#include <gtest/gtest.h>

namespace cw::render {
namespace {

TEST(Effects, AllAndNone) {
    std::string error;
    const auto all = parseEffects("all", error);
    ASSERT_TRUE(all) << error;
    EXPECT_EQ(*all, Effects{});
    const auto none = parseEffects("none", error);
    ASSERT_TRUE(none) << error;
    EXPECT_FALSE(none->shadows || none->ssao || none->sky || none->fog || none->tonemap || none->fxaa || none->legend);
    EXPECT_EQ(toString(*all), "all");
    EXPECT_EQ(toString(*none), "none");
}

TEST(Effects, PlainNamesSwitchOnJustThose) {
    std::string error;
    const auto effects = parseEffects("sky, fog", error);
    ASSERT_TRUE(effects) << error;
    EXPECT_TRUE(effects->sky);
    EXPECT_TRUE(effects->fog);
    EXPECT_FALSE(effects->shadows || effects->ssao || effects->tonemap || effects->fxaa || effects->legend);
    EXPECT_EQ(toString(*effects), "sky,fog");
}

TEST(Effects, RemovalsStartFromAll) {
    std::string error;
    const auto effects = parseEffects("-fxaa,-legend", error);
    ASSERT_TRUE(effects) << error;
    EXPECT_FALSE(effects->fxaa);
    EXPECT_FALSE(effects->legend);
    EXPECT_TRUE(effects->shadows && effects->ssao && effects->sky && effects->fog && effects->tonemap);
    const auto fromNone = parseEffects("none,shadows", error);
    ASSERT_TRUE(fromNone) << error;
    EXPECT_EQ(toString(*fromNone), "shadows");
    const auto fromAll = parseEffects("all,-ssao", error);
    ASSERT_TRUE(fromAll) << error;
    EXPECT_EQ(toString(*fromAll), "shadows,sky,fog,tonemap,fxaa,legend");
}

TEST(Effects, ToStringReadsBack) {
    Effects effects;
    effects.ssao = false;
    effects.legend = false;
    std::string error;
    const auto back = parseEffects(toString(effects), error);
    ASSERT_TRUE(back) << error;
    EXPECT_EQ(*back, effects);
}

TEST(Effects, UnknownWordIsNamed) {
    std::string error;
    EXPECT_FALSE(parseEffects("shadows,bloom", error));
    EXPECT_NE(error.find("'bloom'"), std::string::npos) << error;
    EXPECT_FALSE(parseEffects("", error));
    EXPECT_FALSE(parseEffects("shadows,,fog", error));
    EXPECT_FALSE(parseEffects("sky,all", error)) << "all only starts a list";
}

}  // namespace
}  // namespace cw::render
