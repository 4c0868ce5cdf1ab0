#pragma once
// The particle loops, written once as functors with SK_HD call operators: the OpenMP backend
// runs them in a parallel for, the CUDA backend in a kernel. Physics formulas come from
// libsim/physics (sph/, rheology/); the headers under passes/ only arrange them over neighbours,
// one job each.
#include "passes/neighbours.h"   // cell keys, cell ranges, the sort's gathers
#include "passes/walls.h"        // walls' viscous velocity and pressure from the fluid
#include "passes/rheology.h"     // velocity gradient, SPS and rheology pre-passes, yield, deposition
#include "passes/force.h"        // continuity, momentum, density diffusion; dt signal
#include "passes/pore_pressure.h"  // materials[].pore_pressure: start, rate, sub-step
#include "passes/integrate.h"    // Verlet, Symplectic, periodic wrap
#include "passes/implicit_viscosity.h"  // viscosity.implicit: the backward-Euler viscous solve
