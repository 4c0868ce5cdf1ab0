#pragma once
// The USGS large debris-flow flume (Iverson et al. 2011; the thesis's set-up) as a prepared
// scene, in a local frame: x downslope (horizontal), y across, z up; the headgate's foot at
// the origin. Along-bed distance s (the flume's x of the papers) runs from the top of the
// channel (s = 82.5 - 95 m) through the 31 degree chute to a catenary transition (s = 74 ..
// 82.5 m, tan(angle) linear in s) and the 2.4 degree runout pad.
#include <cstddef>
#include <optional>
#include <string>

#include "sekiryu/terrain/prepare.h"

namespace sekiryu::terrain {

struct FlumeOptions {
  double dp = 0.05;                 // m
  // Geometry (the facility); change only for studies of it.
  double length = 95;               // m of channel, ending at the mouth s = transition_end
  double slope_deg = 31, pad_slope_deg = 2.4;
  double transition_start = 74, transition_end = 82.5;  // m, along the bed
  double width = 2, wall_height = 1.2;                  // m
  double reservoir_wall_height = 2.4;                   // m, walls behind the gate (s < 0)
  double pad_length = 40, pad_width = 8;                // m (runouts of 114 m from the gate were measured)
  double bed_start = 6, bed_end = 53;                   // m, along the bed
  std::optional<double> bed_depth;  // m, default 0.12
  double source_volume = 6;         // m3, a wedge behind the gate with a horizontal free surface
  double gate_height = 2.2;         // m
  double gate_speed = 5;            // m/s, the gate lifts along the bed normal
  bool no_bed = false;              // bare bed (USGS tests I and J)
  int layers = 3;
  // Scene.
  std::string materials;            // materials file; empty: built-in defaults (docs/terrain.md)
  std::string source_material, bed_material;
  double t_end = 20, output_every = 0.1, zeta = 20;
  std::string name;
  size_t max_particles = 50'000'000;
  bool overwrite = false;
  std::string out;
};

// Writes OUT/scene.yaml, particles.h5, summary.json as terrain::prepare does (no georef: the
// frame is local). Throws InputError on bad options; nothing is left behind on error.
PrepareResult prepare_usgs_flume(const FlumeOptions& opt);

}  // namespace sekiryu::terrain
