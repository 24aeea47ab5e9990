schema: 1
name: release-strip
description: >
  The coupled release in small: a 30 x 14 mm pillow (2 mm perimeter seal) with a 6 x 3 mm
  heater strip across its middle. The strip seals under vacuum, cools until set, the
  pillow is inflated to 7 kPa (pinched at the seal), and the strip is reheated while
  inflated with cohesive seals: the membrane's cohesive damage, with G_c(T) and
  sigma_max(T) from the temperature of every macro-step, opens the seal and the shape
  re-converges to the plain pillow's. The bond card's hot end is weakened (an override,
  assumed: 1 N/m above 200 degC) so that the small pillow's membrane forces can open it.
geometry:
  units: mm
  outline:
    shape: rectangle
    size: [30, 14]
    seal_width: 2 mm
  heaters:
    - name: strip
      side: top
      shape: strip
      from: [0, -3]
      to: [0, 3]
      width: 3 mm
      electrodes:
        - {name: south, segment: [[-1.5, -3], [1.5, -3]]}
        - {name: north, segment: [[-1.5, 3], [1.5, 3]]}
materials:
  overrides:
    bond:
      peel_table:
        x: [23 degC, 180 degC, 200 degC]
        y: [0.7 N/mm, 0.1 N/mm, 0.001 N/mm]
        source: "assumed: the card's 7:1 table, then weakened to 1 N/m at 200 degC so that the small pillow's membrane opens the hot seal"
      cohesive_strength: 20 MPa   # assumed: ten times the card's, so that delta_f = 2 G_c / sigma_max = 0.14 mm lies below the 1 mm elements
mesh:
  size_max: 2 mm
  size_min: 1 mm
  grading: 3 mm
stages:
  - name: form
    pressure: -80 kPa
    heaters: {strip: 1.0 W}
    duration: 4 s
  - name: cool
    pressure: -80 kPa
    until: set
    duration: 30 s
  - name: inflate
    pressure: 7 kPa
    until: converged
    duration: 0.1 s
  - name: release
    pressure: 7 kPa
    heaters: {strip: 1.0 W}
    until: released
    duration: 20 s
outputs: [seal_map, volume, transition_times]
solver:
  seal: {mode: cohesive, load_radius: 3 mm}
  membrane:
    ramp_time: 1 ms
    mass_scaling: 1e-6 s
    residual_tol: 1e-4
    energy_tol: 1e-6
