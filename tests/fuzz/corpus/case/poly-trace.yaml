schema: 1
name: fuzz
geometry:
  units: mm
  tolerance: 0.05 mm
  outline:
    shape: polygon
    points: [[-50, -30], [50, -30], [50, 30], [0, 40], [-50, 30]]
    seal_width: 0.4 cm
  heaters:
    - name: h
      side: top
      shape: trace
      points: [[-20, 0], [0, 10], [20, 0]]
      widths: [2 mm, 3 mm, 2 mm]
      electrodes:
        - {name: a, segment: [[-18, 0.5], [-18, 1.5]]}
        - {name: b, segment: [[18, 0.5], [18, 1.5]]}
mesh:
  size_max: 4 mm
  size_min: 1 mm
  grading: 5 mm
  min_angle_warn: 25 deg
  optimize: false
stages:
  - name: heat
    pressure: -80 kPa
    heaters: {h: 2 A}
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
