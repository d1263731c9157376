#pragma once
// The blocks phase of generalize() (seed §4.2): every cell of every LOA minus its buffered roads,
// water and landmarks, sparse cells shrunk, slivers removed (core/blocks.h), largest cells first;
// a cell a coarser LOA has unchanged takes the finer LOA's blocks.

#include "core/LoaWork.h"
#include "core/PreparedInputs.h"

#include <vector>

namespace cw::generalization::core {

/// The road buffer chunks and water tiles in one grid, and per LOA its landmarks' footprints.
Obstacles indexObstacles(const PreparedInputs& inputs, const Buffers& buffers, const std::vector<LoaWork>& work);

/// Fills every work[loa].cellBlocks. parentCell[loa][c] is the cell of LOA loa + 1 holding cell c.
void buildBlocks(Run& run, const PreparedInputs& inputs, const std::vector<LoaPlan>& plans, const Obstacles& obstacles,
                 const std::vector<std::vector<int>>& parentCell, std::vector<LoaWork>& work);

}  // namespace cw::generalization::core
