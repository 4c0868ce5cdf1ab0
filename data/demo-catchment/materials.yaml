# Demo catchment materials (scene format, docs/scene.md): read by `sekiryu prepare --materials`
# and written into scene.yaml with every key. Indices follow this order: 0 debris, 1 channel-bed.
materials:
  - name: debris            # the landslide source: a saturated, cohesive gravelly mud
    rho0: 1900
    rheology: hbp
    mu: 10                  # Pa s^n, consistency
    n: 1.0
    m: 100                  # s, Papanastasiou exponent
    yield: mohr_coulomb
    phi: 30
    cohesion: 50            # Pa
    saturated: true         # yield on p' = p - p_w: the pore water carries part of the weight
    porosity: 0.4
    water_content: 0.4
    pore_fluid_rho0: 1000
  - name: channel-bed       # the erodible bed of the upper channel, 1 m deep
    rho0: 2000
    rheology: hbp
    mu: 10
    n: 1.0
    m: 100
    yield: mohr_coulomb
    phi: 30
    cohesion: 100
    erodible: true
    porosity: 0.4
    water_content: 0.25
