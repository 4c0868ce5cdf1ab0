#pragma once
// Private: what the gauges' files share (gauges.cpp: evaluations; gauges_scene.cpp: the scene's
// `gauges:` section; gauges_series.cpp: the series over a run's snapshots).
#include "sekiryu/post/gauges.h"

namespace sekiryu::post::detail {
// Names unique, non-empty and no path separator; normals non-zero; boxes with min <= max.
void check_names(const GaugeSet& gauges);
}  // namespace sekiryu::post::detail
