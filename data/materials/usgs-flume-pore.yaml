# The USGS flume with the thesis's Table 4.2 materials and the pore pressure transported
# (docs/pore_pressure.md): `sekiryu prepare --usgs-flume --materials data/materials/usgs-flume-pore.yaml`.
# One file per bed water content: the USGS tests A, C, F, G, H had 0.280, 0.253, 0.220, 0.183,
# 0.148 (../../shared/reference/usgs_flume_iverson2011.csv); change the bed's water_content.
# The pore pressure is transported in the bed only, as in the thesis (Table 4.2 gives water content,
# K and k for the bed sediment). The source's phi 25 is the saturated mixture's (the sediment's own
# is ~40): its yield reads p' = p. Transported in the source too, the undrained unloading would keep
# the effective stress of the 1.9 m deep wedge as it thins to 0.2 m and stop the flow on the chute;
# `saturated: true` (3.16) would lower the friction a second time.
# k: the table's "hydraulic permeability 1e-8 m2" taken as a conductivity in m/s (its
# equations need m/s; docs/pore_pressure.md, "Units of k"). The beds were unsaturated with no
# water table (Iverson et al. 2011): p_w starts at zero and comes from the loading only.
materials:
  - name: debris          # water-saturated debris, the 6 m3 source
    rho0: 2010
    rheology: hbp
    mu: 2.01              # Pa s^n: nu 0.001 m2/s x rho
    n: 0.95               # Table 4.4
    m: 100
    yield: mohr_coulomb
    phi: 25
    cohesion: 0
    porosity: 0.45
    water_content: 0.45   # saturated
  - name: bed             # the 12 cm erodible bed, x = 6 .. 53 m
    rho0: 1650
    rheology: hbp
    mu: 3.3               # nu 0.002 m2/s x rho
    n: 0.95
    m: 100
    yield: mohr_coulomb
    phi: 40
    cohesion: 1
    erodible: true
    porosity: 0.4
    water_content: 0.22
    pore_pressure: thesis  # or storage; off for the 3.16 fallback (p' = p: an unsaturated bed)
    pore_pressure_start: zero
    hydraulic_conductivity: 1.0e-8
    water_bulk_modulus: 2.0e9
