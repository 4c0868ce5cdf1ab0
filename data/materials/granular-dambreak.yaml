# The granular dam break's material (`sekiryu bench --case granular`; docs/performance.md): dry
# elastoplastic sand with a Mohr-Coulomb yield. The bench's mu(I) variants add the glass-bead
# mu(I) parameters to it. Built into sekiryu at compile time (libsim/CMakeLists.txt).
materials:
  - name: sand
    rho0: 2600
    rheology: elastoplastic
    yield: mohr_coulomb
    phi: 30
