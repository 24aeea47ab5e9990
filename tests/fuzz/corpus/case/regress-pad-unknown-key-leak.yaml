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
      shape: serpentine
      origin: [-20, -10]
      leg: 20 mm
      pitch: 5 mm
      legs: 4
      angle: 0 deg
      width: 2 mm
      electrodes:
        - {name: a, pad: {shape: rectangle, center: [-19, -10], size: [1.5, 1.5]}}
        - {name: b, pad: {shape: disc, cnameenter: [0, 5], radius: 0.7 mm}}
mesh:
  size_max: 4 mm
  size_min: 1 mm
  grading: 5 mm
  min_angle_wran: 25 deg
  optimize: false
stages:
  - name: heat
    pressure: -80 kPa
    heaters: {h: 3 W}
    duration: 10 s
  - name: cool
    until: cooled
    sntil_temperature: 40 degC
    duration: 60 s
  - name: inflate
    pressure: 15 kPa
    sealed: [h]
    until: converged
    durati~on: 5 s
outputs: [temperature, current, heater_report, seal_map, shape, volume, stress]
