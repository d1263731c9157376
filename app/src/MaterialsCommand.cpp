// `citywall materials list|show|set|preview LIBRARY`: look into a material library (a folder with
// library.json, or `builtin`), change its sizes, tints and probabilities, and see it: a contact
// sheet of every material and a rendered building of every style.

#include "Commands.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <cw/core/Error.h>
#include <cw/materials/MaterialLibrary.h>
#include <cw/materials/MaterialMaps.h>

#include "ContactSheet.h"
#include "MaterialLibraryEdit.h"
#include "StylePreview.h"

namespace cw::app {
namespace {

constexpr const char* kBuiltIn = "builtin";

/// LIBRARY: `builtin`, a folder with library.json, or the library.json itself.
std::filesystem::path libraryFolder(const std::string& spec) {
    const std::filesystem::path path(spec);
    return path.filename() == "library.json" ? path.parent_path() : path;
}

materials::MaterialLibrary openLibrary(const std::string& spec) {
    return spec == kBuiltIn ? materials::builtInMaterialLibrary() : materials::loadMaterialLibrary(libraryFolder(spec));
}

std::string number(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", value);
    return text;
}

std::string percent(double weight, double total) {
    return number(total > 0.0 ? std::round(1000.0 * weight / total) / 10.0 : 0.0) + " %";
}

std::string sizeText(const materials::Material& material) {
    return number(material.size_m[0]) + " x " + number(material.size_m[1]) + " m";
}

std::string tintText(const materials::Material& material) {
    return number(material.tint[0]) + " " + number(material.tint[1]) + " " + number(material.tint[2]);
}

std::string mapsText(const materials::Material& material) {
    std::string maps = "albedo";
    if (!material.normal.empty()) maps += ",normal";
    if (!material.orm.empty()) maps += ",orm";
    return maps;
}

double totalStyleProbability(const materials::MaterialLibrary& library) {
    return std::accumulate(library.styles.begin(), library.styles.end(), 0.0,
                           [](double sum, const materials::Style& style) { return sum + style.probability; });
}

/// "brick_red 0.7 (70 %), brick_dark 0.3 (30 %)".
std::string choicesText(const materials::MaterialLibrary& library, const std::vector<materials::WeightedMaterial>& choices) {
    double total = 0.0;
    for (const materials::WeightedMaterial& choice : choices) total += choice.probability;
    std::string text;
    for (const materials::WeightedMaterial& choice : choices) {
        if (!text.empty()) text += ", ";
        text += library.materials[choice.material].name + " " + number(choice.probability) + " (" + percent(choice.probability, total) + ")";
    }
    return text;
}

void printStyleCategories(const materials::MaterialLibrary& library, const materials::Style& style, const char* indent) {
    for (std::size_t c = 0; c < materials::kCategoryCount; ++c) {
        if (style.categories[c].empty()) continue;
        std::printf("%s%-14s %s\n", indent, std::string(materials::categoryName(static_cast<materials::Category>(c))).c_str(),
                    choicesText(library, style.categories[c]).c_str());
    }
}

int listLibrary(const std::string& spec) {
    const materials::MaterialLibrary library = openLibrary(spec);
    std::printf("%s: %zu materials, %zu styles\n", library.source.c_str(), library.materials.size(), library.styles.size());
    std::printf("materials:\n  %-22s %-14s %-14s %-18s %s\n", "name", "category", "size_m", "maps", "tint");
    for (const materials::Material& material : library.materials) {
        std::printf("  %-22s %-14s %-14s %-18s %s\n", material.name.c_str(), std::string(materials::categoryName(material.category)).c_str(),
                    sizeText(material).c_str(), mapsText(material).c_str(), tintText(material).c_str());
    }
    const double total = totalStyleProbability(library);
    std::printf("styles:\n");
    for (const materials::Style& style : library.styles) {
        std::printf("  %-22s probability %s (%s of buildings)\n", style.name.c_str(), number(style.probability).c_str(),
                    percent(style.probability, total).c_str());
        printStyleCategories(library, style, "    ");
    }
    return 0;
}

/// "builtin:brick (generated at any size)" or "/lib/a.jpg (2048 x 2048 px)".
std::string mapText(const std::string& map) {
    if (map.empty()) return "-";
    if (map.starts_with("builtin:")) return map + " (generated at any size)";
    const materials::Image image = materials::readImage(map);
    return map + " (" + std::to_string(image.width) + " x " + std::to_string(image.height) + " px)";
}

void showMaterial(const materials::MaterialLibrary& library, std::uint32_t index) {
    const materials::Material& material = library.materials[index];
    std::printf("material %s (materials[%u] of %s)\n", material.name.c_str(), index, library.source.c_str());
    std::printf("  %-10s %s\n", "category", std::string(materials::categoryName(material.category)).c_str());
    std::printf("  %-10s %s (one repeat of the maps)\n", "size_m", sizeText(material).c_str());
    std::printf("  %-10s %s (linear factor on the albedo)\n", "tint", tintText(material).c_str());
    std::printf("  %-10s %s\n", "albedo", mapText(material.albedo).c_str());
    std::printf("  %-10s %s\n", "normal", mapText(material.normal).c_str());
    std::printf("  %-10s %s\n", "orm", mapText(material.orm).c_str());
    bool used = false;
    for (const materials::Style& style : library.styles) {
        const auto& choices = style.categories[static_cast<std::size_t>(material.category)];
        double total = 0.0, weight = 0.0;
        for (const materials::WeightedMaterial& choice : choices) {
            total += choice.probability;
            if (choice.material == index) weight += choice.probability;
        }
        const bool listed = std::any_of(choices.begin(), choices.end(), [&](const auto& choice) { return choice.material == index; });
        if (!listed) continue;
        std::printf("  %-10s style %s, weight %s (%s of its %s)\n", used ? "" : "used by", style.name.c_str(), number(weight).c_str(),
                    percent(weight, total).c_str(), std::string(materials::categoryName(material.category)).c_str());
        used = true;
    }
    if (!used) std::printf("  %-10s no style\n", "used by");
}

void showStyle(const materials::MaterialLibrary& library, std::uint32_t index) {
    const materials::Style& style = library.styles[index];
    std::printf("style %s (styles[%u] of %s)\n", style.name.c_str(), index, library.source.c_str());
    std::printf("  %-14s %s (%s of buildings)\n", "probability", number(style.probability).c_str(),
                percent(style.probability, totalStyleProbability(library)).c_str());
    printStyleCategories(library, style, "  ");
}

int showEntry(const std::string& spec, const std::string& name) {
    const materials::MaterialLibrary library = openLibrary(spec);
    const auto material = library.findMaterial(name);
    const auto style = library.findStyle(name);
    if (!material && !style) throw Error(library.source, "no material or style '" + name + "'");
    if (material) showMaterial(library, *material);
    if (material && style) std::printf("\n");
    if (style) showStyle(library, *style);
    return 0;
}

struct SetArguments {
    std::string library;
    MaterialEdit edit;
    std::vector<double> size_m, tint;
};

int setEntry(SetArguments& arguments) {
    if (arguments.library == kBuiltIn)
        throw Error(kBuiltIn, "the built-in library is read-only (set edits a folder's library.json)");
    if (!arguments.size_m.empty()) arguments.edit.size_m = std::array<double, 2>{arguments.size_m[0], arguments.size_m[1]};
    if (!arguments.tint.empty()) arguments.edit.tint = std::array<double, 3>{arguments.tint[0], arguments.tint[1], arguments.tint[2]};
    const std::filesystem::path folder = libraryFolder(arguments.library);
    for (const std::string& change : editMaterialLibrary(folder, arguments.edit)) std::printf("%s\n", change.c_str());
    std::printf("wrote %s\n", (folder / "library.json").string().c_str());
    return 0;
}

struct PreviewArguments {
    std::string library;
    std::string outDirectory, sheetFile, renderFile;
    ContactSheetOptions sheet;
    std::vector<int> frame_px{320, 400};
    std::uint32_t textureSize_px = 512;
    bool quiet = false;
};

void printPlaced(const char* what, const std::vector<std::string>& names, const CaptionedGrid& grid, const std::filesystem::path& file) {
    std::printf("%s: %zu tiles -> %s (%d x %d px)\n", what, names.size(), file.string().c_str(), grid.sheet.width, grid.sheet.height);
    for (std::size_t i = 0; i < names.size(); ++i)
        std::printf("  %-22s at %d,%d\n", names[i].c_str(), grid.pictureOrigin_px[i].first, grid.pictureOrigin_px[i].second);
}

int previewLibrary(const PreviewArguments& arguments) {
    std::filesystem::path sheetFile = arguments.sheetFile, renderFile = arguments.renderFile;
    if (!arguments.outDirectory.empty()) {
        if (sheetFile.empty()) sheetFile = std::filesystem::path(arguments.outDirectory) / "contact-sheet.png";
        if (renderFile.empty()) renderFile = std::filesystem::path(arguments.outDirectory) / "styles.png";
    }
    if (sheetFile.empty() && renderFile.empty()) throw Error("materials preview: name an output (--out DIR, --sheet FILE.png, --render FILE.png)");
    const materials::MaterialLibrary library = openLibrary(arguments.library);

    // Everything is made before anything is written: a failure leaves no output behind.
    std::optional<CaptionedGrid> sheet, styles;
    std::vector<std::string> materialNames, styleNames;
    if (!sheetFile.empty()) {
        sheet = contactSheet(library, arguments.sheet);
        for (const materials::Material& material : library.materials) materialNames.push_back(material.name);
    }
    if (!renderFile.empty()) {
        StylePreviewOptions options;
        options.frame_px = {arguments.frame_px[0], arguments.frame_px[1]};
        options.textureSize_px = arguments.textureSize_px;
        const double total = totalStyleProbability(library);
        std::vector<CaptionedTile> tiles;
        for (StyleFrame& frame : renderStylePreview(library, options)) {
            const materials::Style& style = library.styles[*library.findStyle(frame.style)];
            std::vector<std::string> caption{frame.style, "probability " + number(style.probability) + " (" + percent(style.probability, total) + ")"};
            caption.insert(caption.end(), frame.materials.begin(), frame.materials.end());
            tiles.push_back({std::move(frame.frame), std::move(caption)});
            styleNames.push_back(frame.style);
        }
        CaptionedGridLayout layout;
        layout.columns = static_cast<int>(tiles.size());
        layout.tileWidth_px = options.frame_px.x;
        layout.tileHeight_px = options.frame_px.y;
        styles = composeCaptionedGrid(tiles, layout);
    }
    for (const std::filesystem::path& file : {sheetFile, renderFile}) {
        if (!file.empty() && file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
    }
    if (sheet) render::writeImage(sheetFile, sheet->sheet);
    if (styles) render::writeImage(renderFile, styles->sheet);
    if (!arguments.quiet) {
        if (sheet) printPlaced("contact sheet", materialNames, *sheet, sheetFile);
        if (styles) printPlaced("style preview", styleNames, *styles, renderFile);
    }
    return 0;
}

CommandRunner addPreview(CLI::App& materials) {
    CLI::App* preview = materials.add_subcommand(
        "preview", "Write a contact sheet PNG of every material and a rendered building of every style (headless GL)");
    auto arguments = std::make_shared<PreviewArguments>();
    preview->add_option("library", arguments->library, "A folder with library.json, or builtin")->required();
    preview->add_option("--out", arguments->outDirectory, "Folder for contact-sheet.png and styles.png");
    preview->add_option("--sheet", arguments->sheetFile, "The contact sheet PNG (instead of OUT/contact-sheet.png)");
    preview->add_option("--render", arguments->renderFile, "The style preview PNG (instead of OUT/styles.png)");
    preview->add_option("--tile-size", arguments->sheet.tile_px, "Contact sheet: pixels per material tile")
        ->check(CLI::Range(16u, 2048u))
        ->capture_default_str();
    preview->add_option("--columns", arguments->sheet.columns, "Contact sheet: tiles per row (default: about square)")
        ->check(CLI::Range(1, 1000));
    preview->add_option("--frame-size", arguments->frame_px, "Style preview: pixels per building, WIDTHxHEIGHT")
        ->delimiter('x')
        ->expected(2)
        ->check(CLI::Range(16, 4096))
        ->capture_default_str();
    preview->add_option("--texture-size", arguments->textureSize_px, "Style preview: texture layer size")
        ->check(CLI::Range(16u, 4096u))
        ->capture_default_str();
    preview->add_flag("-q,--quiet", arguments->quiet, "Print only errors");
    return [arguments] { return previewLibrary(*arguments); };
}

CommandRunner addSet(CLI::App& materials) {
    CLI::App* set = materials.add_subcommand(
        "set", "Change a material's size or tint, a style's probability or a choice's weight (library.json, checked, written atomically)");
    auto arguments = std::make_shared<SetArguments>();
    MaterialEdit& edit = arguments->edit;
    set->add_option("library", arguments->library, "A folder with library.json")->required();
    CLI::Option* material = set->add_option("--material", edit.material, "The material to change");
    CLI::Option* style = set->add_option("--style", edit.style, "The style to change");
    set->add_option("--size-m", arguments->size_m, "Material: real size of one repeat, WIDTH,HEIGHT metres")
        ->delimiter(',')->expected(2)->needs(material);
    set->add_option("--tint", arguments->tint, "Material: linear tint R,G,B (>= 0)")->delimiter(',')->expected(3)->needs(material);
    set->add_option("--probability", edit.probability, "Style: relative weight among the styles (>= 0)")->needs(style);
    CLI::Option* category = set->add_option("--category", edit.category, "Style: the category whose choice to weigh (wall, roof, ...)")
        ->needs(style);
    CLI::Option* choice = set->add_option("--choice", edit.choice, "Style: the material in that category (added when missing)")
        ->needs(category);
    set->add_option("--weight", edit.weight, "Style: the choice's relative weight (>= 0)")->needs(choice);
    category->needs(choice);
    choice->needs(set->get_option("--weight"));
    material->excludes(style);
    return [arguments] { return setEntry(*arguments); };
}

}  // namespace

CommandRunner addMaterialsCommand(CLI::App& parent) {
    CLI::App* materials = parent.add_subcommand("materials", "Look into, edit and preview a material library (a folder or builtin)");
    materials->require_subcommand(1);
    auto library = std::make_shared<std::string>();
    auto name = std::make_shared<std::string>();
    CLI::App* list = materials->add_subcommand("list", "One line per material, then the styles with their probabilities and choices");
    list->add_option("library", *library, "A folder with library.json, or builtin")->required();
    CLI::App* show = materials->add_subcommand("show", "One material's or style's details, map files and their pixel sizes");
    show->add_option("library", *library, "A folder with library.json, or builtin")->required();
    show->add_option("name", *name, "The material or style")->required();
    const CommandRunner set = addSet(*materials);
    const CommandRunner preview = addPreview(*materials);
    return [=] {
        if (list->parsed()) return listLibrary(*library);
        if (show->parsed()) return showEntry(*library, *name);
        if (materials->get_subcommand("set")->parsed()) return set();
        return preview();
    };
}

}  // namespace cw::app
