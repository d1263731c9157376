#pragma once
// Runs the citywall executable as a user does, and reads back what it wrote.

#include <cw/scene/SceneFile.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "TestData.h"  // CW_REQUIRE_TEST_DATA, CW_REQUIRE_DISPLAY

namespace cw::test {

namespace fs = std::filesystem;

struct RunResult {
    int exitCode = -1;
    std::string output;  // stdout and stderr together
};

inline std::string quoted(const std::string& text) { return "'" + text + "'"; }

inline RunResult runCitywall(const std::string& arguments, const fs::path& scratch) {
    const fs::path log = scratch / "citywall.log";
    const std::string command = quoted(CW_CITYWALL_EXE) + " " + arguments + " > " + quoted(log.string()) + " 2>&1";
    RunResult result;
    const int status = std::system(command.c_str());
    result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream stream(log);
    std::stringstream text;
    text << stream.rdbuf();
    result.output = text.str();
    return result;
}

inline nlohmann::json readJson(const fs::path& path) {
    std::ifstream stream(path);
    return nlohmann::json::parse(stream);
}

inline cw::scene::SceneFile openScene(const fs::path& path) { return cw::scene::SceneFile::open(path); }

// Nothing but the expected outputs: no temporaries or half-written files left behind.
inline std::vector<std::string> leftoverTemporaries(const fs::path& directory) {
    std::vector<std::string> leftovers;
    for (const auto& entry : fs::recursive_directory_iterator(directory)) {
        if (entry.path().filename().string().find(".tmp") != std::string::npos) leftovers.push_back(entry.path());
    }
    return leftovers;
}

}  // namespace cw::test
