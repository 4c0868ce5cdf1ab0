# The USGS debris-flow flume's default materials (`sekiryu prepare --usgs-flume` without
# --materials; docs/terrain.md): a saturated sand-gravel-mud mixture for the source and the bed
# (friction ~40 degrees, as measured; ../../shared/reference/README.md), cohesionless. Built into
# sekiryu at compile time (libterrain/CMakeLists.txt); scene format, docs/scene.md.
materials:
  - name: debris          # the 6 m3 source
    rho0: 2000
    rheology: hbp
    mu: 1.0               # Pa s^n, consistency
    n: 1.0
    m: 100                # s, Papanastasiou
    yield: mohr_coulomb
    phi: 40
    cohesion: 0
  - name: bed             # the 12 cm erodible bed, x = 6 .. 53 m
    rho0: 2000
    rheology: hbp
    mu: 1.0
    n: 1.0
    m: 100
    yield: mohr_coulomb
    phi: 40
    cohesion: 0
    erodible: true
    porosity: 0.4
    water_content: 0.22
