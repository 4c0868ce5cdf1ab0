# The USGS flume with the thesis's Table 4.2 materials and the pore pressure transported
# (docs/pore_pressure.md): `sekiryu prepare --usgs-flume --materials data/materials/usgs-flume-pore.yaml`.
# One file per bed water content: the USGS tests A, C, F, G, H had 0.280, 0.253, 0.220, 0.183,
# 0.148 (../../shared/reference/usgs_flume_iverson2011.csv); change the bed's water_content.
# k: the table's "hydraulic permeability 1e-8 m2" taken as a conductivity in m/s (its
# equations need m/s; docs/pore_pressure.md, "Units of k").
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
    pore_pressure: thesis
    hydraulic_conductivity: 1.0e-8
    water_bulk_modulus: 2.0e9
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
    pore_pressure: thesis
    hydraulic_conductivity: 1.0e-8
    water_bulk_modulus: 2.0e9
