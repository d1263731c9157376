// The renderer's program builder (render/src/gl/GlProgram): a shader that does not build throws
// cw::Error naming the stage file and, from the driver's log, file:line, in one line.

#include "gl/GlProgram.h"

#include <algorithm>
#include <string>

#include <cw/shaders/ShaderLibrary.h>

#include <gtest/gtest.h>

#include "GlTestContext.h"
#include "ThrownError.h"

namespace {

using cw::test::thrownMessage;

TEST(GlProgram, BuildsTheRenderersPrograms) {
    CW_REQUIRE_GL();
    const cw::render::gl::Program program =
        cw::render::gl::buildProgram("fullscreen.vert.glsl", "tonemap.frag.glsl", {});
    EXPECT_NE(program.id(), 0u);
}

TEST(GlProgram, ACompileFailureNamesTheFileAndLineInOneLine) {
    CW_REQUIRE_GL();
    // CW_CASCADES sizes arrays in lighting.frag.glsl: an undeclared name there fails to compile at
    // the first of those lines.
    const cw::shaders::ShaderFile* lighting = cw::shaders::findShaderFile("lighting.frag.glsl");
    ASSERT_NE(lighting, nullptr);
    const std::string_view source = lighting->source;
    const std::size_t firstUse = source.find("[CW_CASCADES]");
    ASSERT_NE(firstUse, std::string_view::npos);
    const auto line = 1 + std::count(source.begin(), source.begin() + static_cast<std::ptrdiff_t>(firstUse), '\n');
    const std::string defines[] = {"CW_SHADOWS", "CW_CASCADES undeclaredCascadeCount"};
    const std::string error =
        thrownMessage([&] { cw::render::gl::buildProgram("fullscreen.vert.glsl", "lighting.frag.glsl", defines); });
    EXPECT_EQ(error.rfind("lighting.frag.glsl: shader compile failed: ", 0), 0u) << error;
    EXPECT_NE(error.find("lighting.frag.glsl:" + std::to_string(line) + ": "), std::string::npos)
        << "file:line from the log: " << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
}

TEST(GlProgram, AMissingStageFileNamesTheProgram) {
    CW_REQUIRE_GL();
    const std::string error =
        thrownMessage([] { cw::render::gl::buildProgram("fullscreen.vert.glsl", "missing.frag.glsl", {}); });
    EXPECT_EQ(error.rfind("shader program fullscreen.vert.glsl + missing.frag.glsl: ", 0), 0u) << error;
    EXPECT_NE(error.find("missing.frag.glsl"), std::string::npos) << error;
}

}  // namespace
