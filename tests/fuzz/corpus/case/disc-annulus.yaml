schema: 1
name: fuzz
geometry:
  units: mm
  tolerance: 0.05 mm
  outline:
    shape: disc
    center: [0, 0]
    radius: 50 mm
    seal_width: 5 mm
  heaters:
    - name: h
      side: top
      shape: annulus
      center: [0, 0]
      inner_radius: 8 mm
      outer_radius: 11 mm
      electrodes:
        - {name: a, segment: [[8.5, 0], [10.5, 0]]}
        - {name: b, segment: [[-8.5, 0], [-10.5, 0]]}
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
