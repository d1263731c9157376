#pragma once
// A LOA 0 building's mesh split by what each part of its facade shows, for formats that cannot
// compose a wall and its windows per pixel (glTF): the roof, plain wall, and per floor band the
// ground windows, the door column and the upper windows, each as its own triangles. Texture
// coordinates follow facades.glsl, so an exported city looks as the renderer draws it.

#include <cw/generalization/bake.h>
#include <cw/generalization/facades.h>

#include <array>
#include <cstddef>
#include <cstdint>

namespace cw::generalization {

/// What a piece of a facade shows; the values index FacadeTiles::pieces.
enum class FacadeTile : std::uint8_t { Roof = 0, Wall = 1, GroundWindow = 2, UpperWindow = 3, Door = 4 };
inline constexpr std::size_t kFacadeTileCount = 5;

/// Which openings a building's materials have (a missing one leaves its tiles plain wall, and a
/// missing door a ground window, as the renderer does).
struct FacadeOpenings {
    bool groundWindow = false, upperWindow = false, door = false;
    /// The door material's height (size_m[1]): its tile reaches that high, plain wall above it up to
    /// the ground floor's top; 0 or more than the ground floor: the whole ground floor.
    float doorHeight_m = 0.0f;
};

/// Per FacadeTile, the triangles that show it. uvs_m holds the coordinates its texture repeats over,
/// V up: Roof and Wall the mesh's metres; GroundWindow (window columns, ground floors), Door (its
/// column, the door's height) and
/// UpperWindow (window columns, upper floors from the top of the ground floor), one tile per unit.
/// windowU and surfaces stay empty.
struct FacadeTiles {
    std::array<TriangleMesh, kFacadeTileCount> pieces;
};

/// Splits `mesh` (from bakeCityAsItIs(), texture coordinates set) by its `layout`'s floor bands and
/// door column. Party walls, wall remainders above the last full floor and the parts of the ground
/// floor beside a door stay whole: only the seams between tiles of different kinds are cut.
FacadeTiles splitFacade(const TriangleMesh& mesh, const FacadeLayout& layout, const FacadeOpenings& openings);

}  // namespace cw::generalization
