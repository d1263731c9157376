// The renderer's program builder (render/src/gl/GlProgram): a shader that does not build throws
// cw::Error naming the stage file and, from the driver's log, file:line, in one line.

#include "gl/GlProgram.h"

#include <string>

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
    // CW_CASCADES sizes arrays on lighting.frag.glsl's lines 38 and 39: an undeclared name there
    // fails to compile at those lines.
    const std::string defines[] = {"CW_SHADOWS", "CW_CASCADES undeclaredCascadeCount"};
    const std::string error =
        thrownMessage([&] { cw::render::gl::buildProgram("fullscreen.vert.glsl", "lighting.frag.glsl", defines); });
    EXPECT_EQ(error.rfind("lighting.frag.glsl: shader compile failed: ", 0), 0u) << error;
    EXPECT_NE(error.find("lighting.frag.glsl:38: "), std::string::npos) << "file:line from the log: " << error;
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
