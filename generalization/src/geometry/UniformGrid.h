#pragma once
// The uniform grid index of the generalization code (one for every sub-folder): which items may lie
// near a point or a box. GridCells is the cell arithmetic; UniformGrid files items known up front
// (compressed rows), GrowingGrid files them one by one while the caller queries what it has so far.
//
//     const GridCells cells = GridCells::covering(extent, 50.0);
//     const UniformGrid grid(cells, boxes);                 // item i has boxes[i]
//     grid.query(box, near);                                // candidates, sorted, each once
//     for (std::uint32_t i : near) if (boxes[i].overlaps(box)) ...
//
// A grid only narrows the search: every query returns a superset of what touches it, and callers
// test the candidates exactly, so the cell size changes speed, never a result.

#include "geometry/Box2.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

namespace cw::generalization::geometry {

/// Square cells of cellSize_m laid from `origin`, columns x rows of them. Coordinates beyond the
/// grid are clamped to its border cells, so items and queries outside still meet each other.
class GridCells {
public:
    /// The default cap on cells per axis: 2048^2 = 4M cells, beyond which the index costs more
    /// memory than it saves time. Cells grow to keep it.
    static constexpr std::int64_t kMaxCellsPerAxis = 2048;

    /// One cell.
    GridCells() = default;
    /// No cap on the cells per axis: for grids whose cell size already follows the item count.
    static constexpr std::int64_t kUncapped = 0;

    /// Cells over `size` from `origin`: floor(size / cell) + 1 columns and rows, so that the far
    /// edge has a cell of its own. cellSize_m grows where it would need more than maxCellsPerAxis
    /// (at least 2; kUncapped for none).
    GridCells(Point2 origin, Point2 size, double cellSize_m, std::int64_t maxCellsPerAxis = kMaxCellsPerAxis)
        : m_origin(origin) {
        double cell = cellSize_m > 0.0 ? cellSize_m : 1.0;  // also catches NaN
        if (maxCellsPerAxis > 1) {
            const double limit = static_cast<double>(maxCellsPerAxis - 1);
            cell = std::max({cell, size.x / limit, size.y / limit});
        }
        if (!std::isfinite(cell)) return;  // a non-finite extent: one cell
        m_cell_m = cell;
        m_columns = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::max(0.0, size.x) / cell) + 1);
        m_rows = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::max(0.0, size.y) / cell) + 1);
    }
    /// Cells over `extent` from its lower corner; an empty or non-finite extent gives one cell.
    static GridCells covering(const Box2& extent, double cellSize_m, std::int64_t maxCellsPerAxis = kMaxCellsPerAxis) {
        if (extent.empty() || !extent.finite()) return {};
        return {extent.min, extent.size(), cellSize_m, maxCellsPerAxis};
    }

    Point2 origin() const { return m_origin; }
    double cellSize_m() const { return m_cell_m; }
    std::int64_t columns() const { return m_columns; }
    std::int64_t rows() const { return m_rows; }
    std::size_t cellCount() const { return static_cast<std::size_t>(m_columns * m_rows); }

    /// The column holding x, clamped to the grid (NaN goes to 0).
    std::int64_t column(double x) const { return clamped((x - m_origin.x) / m_cell_m, m_columns); }
    /// The row holding y, clamped to the grid (NaN goes to 0).
    std::int64_t row(double y) const { return clamped((y - m_origin.y) / m_cell_m, m_rows); }
    std::size_t index(std::int64_t column, std::int64_t row) const {
        return static_cast<std::size_t>(row * m_columns + column);
    }
    /// The cell holding `point` (clamped).
    std::size_t cellOf(Point2 point) const { return index(column(point.x), row(point.y)); }

    /// Calls visit(cell index) for every cell under `box`, row by row; nothing for an empty box.
    /// Stops, returning false, as soon as visit returns false.
    template <typename Visit>
    bool forEachCell(const Box2& box, Visit&& visit) const {
        if (box.empty()) return true;
        const std::int64_t x0 = column(box.min.x), x1 = column(box.max.x);
        const std::int64_t y0 = row(box.min.y), y1 = row(box.max.y);
        for (std::int64_t y = y0; y <= y1; ++y)
            for (std::int64_t x = x0; x <= x1; ++x)
                if (!visit(index(x, y))) return false;
        return true;
    }

private:
    static std::int64_t clamped(double cells, std::int64_t count) {
        if (!(cells >= 0.0)) return 0;
        const double top = static_cast<double>(count - 1);
        return cells >= top ? count - 1 : static_cast<std::int64_t>(cells);  // truncation is floor here
    }

    Point2 m_origin{0.0};
    double m_cell_m = 1.0;
    std::int64_t m_columns = 1;
    std::int64_t m_rows = 1;
};

/// Items known up front, filed under the cells they lie in: one offset per cell into one id array
/// (compressed rows), ids ascending within a cell. An item lies in every cell its box touches, or in
/// the cells a rasterizer names (build()).
class UniformGrid {
public:
    /// No items, one cell.
    UniformGrid() : m_start(2, 0) {}

    /// Files item i under the cells boxes[i] touches. Empty and non-finite boxes are left out.
    UniformGrid(const GridCells& cells, std::span<const Box2> boxes)
        : UniformGrid(build(cells, boxes.size(), [&](std::size_t item, auto&& file) {
              if (!boxes[item].finite()) return;
              cells.forEachCell(boxes[item], [&](std::size_t cell) { return file(cell), true; });
          })) {}

    /// Files `count` items by a rasterizer: cellsOf(item, file) calls file(cell index) once for each
    /// cell the item lies in (for shapes much thinner than their box, such as diagonal segments).
    template <typename CellsOf>
    static UniformGrid build(const GridCells& cells, std::size_t count, CellsOf&& cellsOf) {
        UniformGrid grid;
        grid.m_cells = cells;
        grid.m_start.assign(cells.cellCount() + 1, 0);
        for (std::size_t item = 0; item < count; ++item)
            cellsOf(item, [&](std::size_t cell) { ++grid.m_start[cell + 1]; });
        for (std::size_t cell = 1; cell < grid.m_start.size(); ++cell) grid.m_start[cell] += grid.m_start[cell - 1];
        grid.m_items.resize(grid.m_start.back());
        std::vector<std::uint32_t> fill(grid.m_start.begin(), grid.m_start.end() - 1);
        for (std::size_t item = 0; item < count; ++item)
            cellsOf(item, [&](std::size_t cell) { grid.m_items[fill[cell]++] = static_cast<std::uint32_t>(item); });
        return grid;
    }

    const GridCells& cells() const { return m_cells; }
    /// The items filed under one cell, ascending.
    std::span<const std::uint32_t> itemsIn(std::size_t cell) const {
        return {m_items.data() + m_start[cell], m_items.data() + m_start[cell + 1]};
    }
    /// The items filed under the cell holding `point` (clamped to the grid).
    std::span<const std::uint32_t> itemsAt(Point2 point) const { return itemsIn(m_cells.cellOf(point)); }

    /// Calls visit(item) for the items filed under the cells `box` touches, once per shared cell.
    /// Stops, returning false, as soon as visit returns false.
    template <typename Visit>
    bool visit(const Box2& box, Visit&& visitItem) const {
        return m_cells.forEachCell(box, [&](std::size_t cell) {
            for (std::uint32_t k = m_start[cell]; k < m_start[cell + 1]; ++k)
                if (!visitItem(m_items[k])) return false;
            return true;
        });
    }

    /// The items visit() meets, sorted and each once, into `items` (cleared first).
    void query(const Box2& box, std::vector<std::uint32_t>& items) const {
        items.clear();
        visit(box, [&](std::uint32_t item) {
            items.push_back(item);
            return true;
        });
        std::sort(items.begin(), items.end());
        items.erase(std::unique(items.begin(), items.end()), items.end());
    }

private:
    GridCells m_cells;
    std::vector<std::uint32_t> m_start;  // items of cell c: m_items[m_start[c] .. m_start[c + 1])
    std::vector<std::uint32_t> m_items;
};

/// Items filed one at a time under the cells their boxes touch (a linked list per cell in two flat
/// arrays), for placement loops that test each candidate against what they have placed so far.
class GrowingGrid {
public:
    explicit GrowingGrid(const GridCells& cells) : m_cells(cells), m_head(cells.cellCount(), -1) {}

    /// Files `id` under the cells `box` touches; an empty or non-finite box is left out.
    void insert(const Box2& box, std::uint32_t id) {
        if (!box.finite()) return;
        m_cells.forEachCell(box, [&](std::size_t cell) {
            m_nodes.push_back({id, m_head[cell]});
            m_head[cell] = static_cast<std::int32_t>(m_nodes.size() - 1);
            return true;
        });
    }

    /// Calls visit(id) for the ids filed under the cells `box` touches, newest first per cell, once
    /// per shared cell. Stops, returning false, as soon as visit returns false.
    template <typename Visit>
    bool visit(const Box2& box, Visit&& visitItem) const {
        return m_cells.forEachCell(box, [&](std::size_t cell) {
            for (std::int32_t n = m_head[cell]; n >= 0; n = m_nodes[static_cast<std::size_t>(n)].next)
                if (!visitItem(m_nodes[static_cast<std::size_t>(n)].id)) return false;
            return true;
        });
    }

private:
    struct Node {
        std::uint32_t id;
        std::int32_t next;
    };
    GridCells m_cells;
    std::vector<std::int32_t> m_head;
    std::vector<Node> m_nodes;
};

}  // namespace cw::generalization::geometry
