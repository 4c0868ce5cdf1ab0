#pragma once
// The demo catchment (data/demo-catchment): a generated, documented terrain with a steep
// channel (30 degrees) opening through a 30 m transition onto a 5 degree fan, in UTM 32N.
// Local coordinates: u east from the west edge, v south from the north edge (m).
#include <string>

namespace sekiryu::terrain {

struct DemoCatchment {
  double x0 = 612000, y0 = 5100000;  // m, north-west corner (EPSG:32632)
  double length = 200, width = 60;   // m
  double cell = 1.0;                 // m, DTM pixels
  double z_top = 1200;               // m at u = 0 on the thalweg
  double steep_deg = 30, fan_deg = 5;
  double transition_start = 90, transition_end = 120;  // m in u: the angle falls linearly
  double thalweg_v = 30;             // m, channel axis
  double bottom_width = 6;           // m, flat channel bottom
  double bank_slope = 0.6;           // dz / d(distance from the bottom's edge), upper channel
  double banks_fade_start = 110, banks_fade_end = 150;  // m in u: banks fade onto the fan
  double counter_slope_start = 175;  // m in u: the opposite valley side, steepening to 60 degrees at the east edge
  double counter_slope_end_tan = 1.7320508075688772;
  double elevation(double u, double v) const;  // m
};

// Writes dtm.tif (GTiff, deflate, float32) and the polygons area.geojson, source.geojson,
// erosion.geojson, check_dam.geojson (a line), buildings.geojson into `dir` (with their CRS
// member). materials.yaml is written by hand (data/demo-catchment/README.md).
void write_demo_catchment(const DemoCatchment& d, const std::string& dir);

}  // namespace sekiryu::terrain
