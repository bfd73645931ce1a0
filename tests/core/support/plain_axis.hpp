#pragma once
// A chart axis for hand-made test charts: unit "u" shown as is, drawn over [0, 10].

#include "core/hq/chart.hpp"

namespace rotorhq::testing {

/// An axis named `name` with distance scale `scale` (the unit "u", no display conversion).
inline hq::ChartAxis PlainAxis(const char* name, double scale) {
  hq::ChartAxis a;
  a.name = name;
  a.unit = a.display_unit = "u";
  a.drawn_min = 0.0;
  a.drawn_max = 10.0;
  a.distance_scale = scale;
  return a;
}

}  // namespace rotorhq::testing
