# The gully's debris as a frictional (elastoplastic Mohr-Coulomb) material: the law
# docs/rheology.md recommends for a mass that slides or stops by Coulomb friction. The HBP keys
# are kept as in materials.yaml; the elastoplastic law uses none of them (no viscosity).
materials:
  - name: debris
    rho0: 1900
    rheology: elastoplastic
    mu: 10
    n: 1.0
    m: 100
    yield: mohr_coulomb
    phi: 30
    cohesion: 50            # Pa
    saturated: false
