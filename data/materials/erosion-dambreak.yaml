# The erosion dam break's materials (`sekiryu bench --case erosion`, the CPU-against-CUDA test
# ErosionDamBreak3D; docs/performance.md): a debris surge onto an erodible, saturated bed.
# Built into sekiryu at compile time (libsim/CMakeLists.txt); scene format, docs/scene.md.
materials:
  - name: debris
    rho0: 1800
    rheology: hbp
    mu: 0.5               # Pa s^n, consistency
    m: 100                # s, Papanastasiou
    yield: mohr_coulomb
    phi: 15
    cohesion: 20
  - name: bed             # the erodible layer downstream of the column
    rho0: 1900
    rheology: hbp
    mu: 0.5
    m: 100
    yield: drucker_prager
    phi: 30
    cohesion: 10
    erodible: true
    porosity: 0.4
    water_content: 0.3
    saturated: true
