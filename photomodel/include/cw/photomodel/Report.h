#pragma once
/// \file
/// The solve's report as JSON, for `citywall model solve --report`:
///
///     {"edge_rms_px": 0.41, "converged": true, "iterations": 7,
///      "parameters": [{"name": "body.depth_m", "value_m": 12.003, "stddev_m": 0.004, "fixed": false}, ...],
///      "photos": [{"id": "p0", "position_m": [x, y, z], "rotation_wxyz": [w, x, y, z], "fx_px": .., "fy_px": ..,
///                  "rms_px": .., "edges": 12}, ...],
///      "edges": [{"index": 0, "photo": "p0", "edge": "block 'body' (box) edge [0, 1]", "rms_px": 0.3, "distrusted": false}, ...],
///      "distrusted_edges": [indices into edges],
///      "texturing": {"texel_m": 0.02, "atlas_px": [2048, 1024],                       (when textured)
///                    "photos": [{"id": "p0", "gain": [r, g, b], "share": 0.4}, ...],
///                    "blocks": [{"id": "body", "seen": 0.83}, ...]}}
///
/// rotation_wxyz is R_world_camera (camera x right, y down, z forward).

#include <string>

#include <cw/photomodel/Project.h>
#include <cw/photomodel/Solver.h>
#include <cw/photomodel/Texturing.h>

namespace cw::photomodel {

/// The report, pretty-printed.
std::string reportJson(const ModelSolution& solution);
/// With the texturing's figures (`project` names the blocks).
std::string reportJson(const Project& project, const ModelSolution& solution, const TexturedModel& texturing);

}  // namespace cw::photomodel
