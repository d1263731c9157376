#pragma once
/// \file
/// PROJECT.json written back (for `citywall model mark`, which adds and removes edges): the text
/// parseProject() reads back as the same Project, written atomically.
///
///     const std::string text = editedProjectJson(originalText, project);  // edges replaced, rest kept
///     cw::writeFileAtomically(path, text);
///
/// Layout: two-space indents, with arrays of numbers and small entries (an edge, a block's params)
/// on one line, as the example has them. Numbers are written so they read back bit for bit.

#include <filesystem>
#include <string>
#include <string_view>

#include <cw/photomodel/Project.h>

namespace cw::photomodel {

/// The whole of `project` as PROJECT.json: parseProject(projectJson(p)) gives p back (its photos'
/// intrinsics come from their camera files, which are not written). Optional entries (guess,
/// yaw_deg, offset_m, position_m, equal, fixed) only where they differ from their defaults.
std::string projectJson(const Project& project);

/// `original` (a project file's text, which parseProject accepted) with its "edges" replaced by
/// `project`'s, every other key kept with its value and in its place: what an edge editor writes,
/// so that nothing but the edges changes. \throws cw::Error naming project.source when `original`
/// is not a JSON object.
std::string editedProjectJson(std::string_view original, const Project& project);

/// projectJson(project) into `path`, atomically (cw::writeFileAtomically). \throws cw::Error.
void writeProjectFile(const std::filesystem::path& path, const Project& project);

}  // namespace cw::photomodel
