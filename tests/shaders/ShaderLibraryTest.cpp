#include <cw/shaders/ShaderLibrary.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "TestData.h"
#include "ThrownError.h"

using namespace cw::shaders;

namespace {

int countOf(const std::string& text, const std::string& what) {
    int count = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++count;
    return count;
}

}  // namespace

TEST(ShaderLibrary, EmbedsTheShaderFilesSortedByName) {
    ASSERT_FALSE(shaderFiles().empty());
    ASSERT_NE(findShaderFile("fullscreen.vert.glsl"), nullptr);
    EXPECT_EQ(findShaderFile("no-such.glsl"), nullptr);
    for (std::size_t i = 1; i < shaderFiles().size(); ++i) EXPECT_LT(shaderFiles()[i - 1].name, shaderFiles()[i].name);
}

TEST(ShaderLibrary, TellsStagesByName) {
    EXPECT_EQ(stageOf("a.vert.glsl"), ShaderStage::Vertex);
    EXPECT_EQ(stageOf("a.frag.glsl"), ShaderStage::Fragment);
    EXPECT_EQ(stageOf("a.comp.glsl"), ShaderStage::Compute);
    EXPECT_EQ(stageOf("common.glsl"), std::nullopt);
}

TEST(ShaderLibrary, ExpandsDefinesAfterVersionAndKeepsLineNumbers) {
    const std::string defines[] = {"SHADOWS 1", "FOG"};
    const ExpandedShader expanded = expandShader("fullscreen.vert.glsl", defines);
    EXPECT_TRUE(expanded.source.starts_with("#version 450 core\n#define SHADOWS 1\n#define FOG\n#line 2 0\n"));
    EXPECT_EQ(expanded.files, std::vector<std::string>{"fullscreen.vert.glsl"});
}

TEST(ShaderLibrary, ExpandsEveryIncludeOnceWithLineDirectives) {
    for (const ShaderFile& file : shaderFiles()) {
        if (!stageOf(file.name)) continue;
        const ExpandedShader expanded = expandShader(file.name, {});
        EXPECT_EQ(countOf(expanded.source, "#include"), 0) << file.name;
        // One "#line 1 n" per included file, each file once.
        EXPECT_EQ(countOf(expanded.source, "#line 1 "), static_cast<int>(expanded.files.size()) - 1) << file.name;
    }
}

TEST(ShaderLibrary, RefusesUnknownFilesAndIncludeFiles) {
    EXPECT_EQ(cw::test::thrownMessage([] { expandShader("missing.frag.glsl", {}); }),
              "no shader file \"missing.frag.glsl\" is embedded");
    EXPECT_EQ(cw::test::thrownMessage([] { expandShader("common.glsl", {}); }),
              "common.glsl: not a stage file (<program>.<vert|frag|comp|geom>.glsl)");
}

TEST(ShaderLibrary, AnnotatesMesaNvidiaAndGlslangLocations) {
    ExpandedShader shader;
    shader.files = {"lighting.frag.glsl", "common.glsl"};
    EXPECT_EQ(annotateShaderLog("0:12(5): error: `x' undeclared", shader), "lighting.frag.glsl:12: error: `x' undeclared\n");
    EXPECT_EQ(annotateShaderLog("1(7) : error C1008: undefined variable", shader), "common.glsl:7: error C1008: undefined variable\n");
    EXPECT_EQ(annotateShaderLog("ERROR: 1:3: 'y' : undeclared identifier", shader), "ERROR: common.glsl:3: 'y' : undeclared identifier\n");
    EXPECT_EQ(annotateShaderLog("7:3(1): error: out of range", shader), "7:3(1): error: out of range\n");
}

TEST(ShaderLibrary, GlslangAcceptsEveryStage) {
    const std::string validator = CW_GLSLANG_VALIDATOR;
    if (validator.empty() || validator.ends_with("NOTFOUND")) {
        if (cw::test::runningUnderCi()) FAIL() << "glslangValidator not found (Debian package glslang-tools)";
        GTEST_SKIP() << "glslangValidator not found (Debian package glslang-tools)";
    }
    const std::filesystem::path dir = cw::test::scratchDirectory("glslang");
    for (const ShaderFile& file : shaderFiles()) {
        const auto stage = stageOf(file.name);
        if (!stage) continue;
        const ExpandedShader expanded = expandShader(file.name, {});
        const std::filesystem::path source = dir / file.name;
        std::ofstream(source) << expanded.source;
        const std::string command = validator + " -S " + std::string(glslangStageName(*stage)) + " " + source.string() + " 2>&1";
        FILE* pipe = ::popen(command.c_str(), "r");
        ASSERT_NE(pipe, nullptr);
        std::string log;
        char buffer[512];
        while (std::fgets(buffer, sizeof buffer, pipe)) log += buffer;
        const int status = ::pclose(pipe);
        EXPECT_EQ(status, 0) << annotateShaderLog(log, expanded);
    }
}
