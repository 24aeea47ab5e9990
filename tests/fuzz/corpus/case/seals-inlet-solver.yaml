schema: 1
name: fuzz
geometry:
  units: mm
  tolerance: 0.05 mm
  outline:
    shape: rectangle
    center: [0, 0]
    size: [100, 60]
    angle: 5 deg
    seal_width: 5 mm
  inlet:
    at: [-47.5, 0]
  seals:
    - name: s1
      shape: polygon
      points: [[20, 15], [30, 15], [30, 20], [20, 20]]
  heaters:
    - name: h
      side: top
      shape: strip
      from: [-20, 0]
      to: [20, 0]
      width: 3 mm
      electrodes:
        - {name: a, segment: [[-20, -1.5], [-20, 1.5]]}
        - {name: b, segment: [[20, -1.5], [20, 1.5]], terminal: negative}
materials:
  sheet: nylon-200d-tpu
  heater: copper-taffeta
  overrides:
    sheet: {youngs_modulus: 480 MPa}
    bond: {peel_table: {x: [23 degC, 180 degC], y: [1.2 N/mm, 0.17 N/mm]}}
mesh:
  size_max: 4 mm
  size_min: 1 mm
  grading: 5 mm
  min_angle_warn: 25 deg
  optimize: false
stages:
  - name: heat
    pressure: -80 kPa
    heaters: {h: 2 W}
    duration: 10 s
  - name: cool
    until: cooled
    until_temperature: 40 degC
    duration: 60 s
  - name: inflate
    pressure: 15 kPa
    sealed: [h]
    until: converged
    duration: 5 s
outputs: [temperature, current, heater_report, seal_map, shape, volume, stress]
solver:
  output_interval: 1 s
  coupling_step: 0.05 s
  electrothermal: {fidelity: layered, convection: natural, rtol: 1e-5, atol: 0.01 K, max_step: 0.2 s, layers: 3}
  seal: {mode: cohesive}
  membrane: {damping: rayleigh, wrinkles: tension_field, mass_scaling: 1e-6 s, ramp_time: 0.01 s, residual_tol: 1e-4, energy_tol: 1e-6, imperfection: 0.01 mm, max_steps: 100000, threads: 2}
