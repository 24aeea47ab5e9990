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
      shape: spiral
      center: [0, 0]
      inner_radius: 3 mm
      pitch: 4 mm
      turns: 2.5
      width: 1.5 mm
      electrodes:
        - {name: a, segment: [[6.5, 0], [7.5, 0]]}
        - {name: b, segment: [[10.5, 0], [11.5, 0]]}
        - {name: c, segment: [[0, 3.5], [0, 4.5]], terminal: floating}
mesh:
  size_max: 4 mm
  size_min: 1 mm
  grading: 5 mm
  min_angle_warn: 25 deg
  optimize: false
stages:
  - name: heat
    pressure: -80 kPa
    heaters: {h: off}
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
