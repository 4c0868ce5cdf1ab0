# Gully catchment materials (scene format, docs/scene.md): read by `sekiryu prepare --materials`.
# The demo's debris (data/demo-catchment/materials.yaml) drained: friction (phi 30 on p, no pore
# water carrying the weight) stops it below the gully mouth, so the run-out is the material's and
# not the valley end's. Saturated (p' = p - p_w), it runs the 5 degree fan to the counter-slope.
materials:
  - name: debris            # the landslide source: a drained, cohesive gravelly mud
    rho0: 1900
    rheology: hbp
    mu: 10                  # Pa s^n, consistency
    n: 1.0
    m: 100                  # s, Papanastasiou exponent
    yield: mohr_coulomb
    phi: 30
    cohesion: 50            # Pa
    saturated: false        # yield on the total pressure
