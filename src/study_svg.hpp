#pragma once
/// \file
/// A study's picture as SVG (for reports): a grid's design-space map of one constraint's g over
/// its first two variables (cells coloured by Level, or by the sign of g where the constraint has
/// no Level, the g = 0 contour by marching squares, the current design), a hypercube's points
/// coloured the same way, or a Monte Carlo study's histogram of g with the line g = 0.

#include <string>

#include "core/design/design.hpp"
#include "sessions/session.hpp"
#include "ui/model/study_table.hpp"

namespace rotorhq::cli {

/// The SVG of `study` (rows `table`) for constraint `constraint` (a g: column of the table; ""
/// for the first). Throws UsageError (cli_common.hpp) for a constraint the table has not, naming
/// those it has. `id_prefix` keeps its element ids apart from other figures of an HTML page.
std::string StudySvg(const sessions::SessionStudy& study, const ui::StudyTable& table,
                     const std::string& constraint, const Design& current,
                     const std::string& id_prefix = "");

}  // namespace rotorhq::cli
