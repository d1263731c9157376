#pragma once
// The JSON report of a preprocessing run (`--report FILE.json`).

#include "Pipeline.h"

#include <nlohmann/json.hpp>

namespace cw::app {

nlohmann::json makeReport(const PreprocessOptions& options, const PreprocessResult& result);

/// The summary table printed at the end of a run on a terminal.
std::string summaryTable(const PreprocessResult& result);

}  // namespace cw::app
