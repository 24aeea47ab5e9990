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
  environment: fuzz-card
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

#--- card
schema: 1
name: still-air
kind: environment
description: Laboratory air at rest around the actuator
properties:
  ambient_temperature:
    value: 23 degC
    source: "paper, Sec. II-B: room temperature of the tests"
  convection_top:
    value: 10 W/m^2/K
    source: "natural convection from a small horizontal plate, Nu = 0.54 Ra^(1/4): 5-12 W/m^2 K"
  convection_bottom:
    value: 10 W/m^2/K
    source: "natural convection, face down (Nu = 0.27 Ra^(1/4)) is lower; 10 taken for both, assumed"
  convection_edge:
    value: 10 W/m^2/K
    source: assumed (same order as the faces)
