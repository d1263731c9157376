#include <cw/render/Renderer.h>

#include <array>
#include <utility>

#include <cw/core/Error.h>

namespace cw::render {
namespace {

using EffectFlag = bool Effects::*;

constexpr std::array<std::pair<std::string_view, EffectFlag>, 10> kEffectNames{{
    {"shadows", &Effects::shadows},
    {"ssao", &Effects::ssao},
    {"sky", &Effects::sky},
    {"fog", &Effects::fog},
    {"bloom", &Effects::bloom},
    {"tonemap", &Effects::tonemap},
    {"fxaa", &Effects::fxaa},
    {"legend", &Effects::legend},
    {"textures", &Effects::textures},
    {"farfield", &Effects::farField},
}};

Effects allEffects(bool on) {
    Effects effects;
    for (const auto& [name, flag] : kEffectNames) effects.*flag = on;
    return effects;
}

std::string_view trim(std::string_view text) {
    while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
    while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
    return text;
}

std::vector<std::string_view> splitWords(std::string_view text) {
    std::vector<std::string_view> words;
    for (;;) {
        const std::size_t comma = text.find(',');
        words.push_back(trim(text.substr(0, comma)));
        if (comma == std::string_view::npos) break;
        text.remove_prefix(comma + 1);
    }
    return words;
}

}  // namespace

Effects parseEffects(std::string_view text) {
    const std::vector<std::string_view> words = splitWords(text);
    // A list of removals alone starts from everything; any plain name starts from nothing, so
    // "ssao,fog" means exactly those two.
    bool onlyRemovals = true;
    for (const std::string_view word : words)
        if (word.empty() || word.front() != '-') onlyRemovals = false;
    Effects effects = allEffects(onlyRemovals);
    for (std::size_t i = 0; i < words.size(); ++i) {
        std::string_view word = words[i];
        if (i == 0 && (word == "all" || word == "none")) {
            effects = allEffects(word == "all");
            continue;
        }
        const bool remove = !word.empty() && word.front() == '-';
        if (remove) word.remove_prefix(1);
        bool known = false;
        for (const auto& [name, flag] : kEffectNames) {
            if (word != name) continue;
            effects.*flag = !remove;
            known = true;
        }
        if (!known) {
            throw Error("effects '" + std::string(text) + "'",
                        "unknown effect '" + std::string(words[i]) +
                            "' (expected all, none or a comma list of shadows, ssao, sky, fog, bloom, tonemap, fxaa, legend, textures, farfield, "
                            "each optionally prefixed with -)");
        }
    }
    return effects;
}

std::string toString(const Effects& effects) {
    if (effects == allEffects(true)) return "all";
    if (effects == allEffects(false)) return "none";
    std::string text;
    for (const auto& [name, flag] : kEffectNames) {
        if (!(effects.*flag)) continue;
        if (!text.empty()) text += ',';
        text += name;
    }
    return text;
}

std::string_view toString(Pass pass) noexcept {
    constexpr std::array<std::string_view, kPassCount> kNames{"shadows", "gbuffer", "ssao",  "lighting",
                                                              "bloom",   "tonemap", "fxaa", "compose"};
    return kNames[static_cast<std::size_t>(pass)];
}

}  // namespace cw::render
