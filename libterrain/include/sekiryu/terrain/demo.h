#pragma once
// The demo catchment (data/demo-catchment): a generated, documented terrain with a steep
// channel (30 degrees) opening through a 30 m transition onto a 5 degree fan that runs off the
// terrain's east edge, in UTM 32N.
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
  // m in u: an opposite valley side from here, steepening to 60 degrees at the east edge; 0: none,
  // the fan runs off the east edge and the flow leaves there (outflow).
  double counter_slope_start = 0;
  double counter_slope_end_tan = 1.7320508075688772;  // also the valley sides' steepest (60 degrees)
  double elevation(double u, double v) const;  // m
};

// Writes dtm.tif (GTiff, deflate, float32) and the polygons area.geojson, source.geojson,
// erosion.geojson, check_dam.geojson (a line), buildings.geojson into `dir` (with their CRS
// member). materials.yaml is written by hand (data/demo-catchment/README.md).
void write_demo_catchment(const DemoCatchment& d, const std::string& dir);

// The gully catchment (data/gully-catchment): the shape of the steep gullies the field cases are
// run on (a 43-30 degree gully on a 5 m DTM, a 3,000 m3 source on its 36.5-33 degree scar), with
// the irregular ground of a real DTM (roughness waves) and a meandering axis. Local coordinates
// as the demo's.
struct GullyCatchment {
  double x0 = 613000, y0 = 5101000;  // m, north-west corner (EPSG:32632)
  double length = 720, width = 160;  // m
  double cell = 5.0;                 // m, DTM pixels
  double z_top = 1800;               // m at u = 0 on the axis
  double steep_top_deg = 43, scar_deg = 30, mouth_deg = 12, fan_deg = 5;  // thalweg angle, linear between the knots
  double scar_end = 220, gully_end = 360, fan_start = 420;                // m in u
  double thalweg_v = 80, meander_amplitude = 8, meander_wavelength = 160;  // m
  double floor_width = 4, side_deg = 35;                                  // the gully's cross-section
  double fan_half_width = 40;        // m off the axis where the fan's valley sides begin
  double counter_slope_start = 660;  // m in u
  double roughness = 1.0;            // m, peak amplitude of the roughness waves (sum of weights 1)
  double source_start = 110;         // m in u: the source covers 110-170 m (36.5-33 degrees)
  double source_length = 60, source_half_width = 8, source_depth = 3.125;  // m: 3,000 m3
  // An erodible bed along the axis (erosion.geojson, material `channel-bed`), from bed_start to
  // bed_end in u, bed_half_width each side, bed_depth deep; none where bed_depth is 0.
  double bed_start = 0, bed_end = 0, bed_half_width = 0, bed_depth = 0;
  double slope_deg(double u) const;      // thalweg angle
  double thalweg_drop(double u) const;   // m below z_top along the axis
  double axis_v(double u) const;         // m, the meandering axis
  double elevation(double u, double v) const;
};

// Writes dtm.tif, area.geojson and source.geojson (and erosion.geojson with a bed) into `dir`;
// materials.yaml is by hand.
void write_gully_catchment(const GullyCatchment& d, const std::string& dir);

}  // namespace sekiryu::terrain
