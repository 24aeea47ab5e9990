schema: 1
name: cycle-50
description: >
  The paper's reconfigurability test (Sec. II-B: 50 form/remove cycles without loss of
  function) on the seal-strip-30x4 actuator: a 60 mm square inflatable with a 30 x 4 mm
  heater. Each cycle: form the seal at 1.5 W under -80 kPa, cool until set, inflate to
  7 kPa, reheat at 1.5 W while inflated until the seal releases, rest (vented, power
  off) until the laminate is below 30 degC everywhere. `repeat: 50` runs the five
  stages 50 times (stage names form-1 ... rest-50).
geometry:
  units: mm
  outline:
    shape: rectangle
    size: [60, 60]
    seal_width: 5 mm
  inlet:
    at: [-27.5, 0]
  heaters:
    - name: strip
      side: top
      shape: strip
      from: [-15, 0]
      to: [15, 0]
      width: 4 mm
      electrodes:
        - {name: west, segment: [[-15, -2], [-15, 2]]}
        - {name: east, segment: [[15, -2], [15, 2]]}
mesh:
  size_max: 3 mm
  size_min: 0.5 mm
  grading: 6 mm
stages:
  - repeat: 50
    stages:
      - name: form
        pressure: -80 kPa
        heaters: {strip: 1.5 W}
        duration: 20 s
      - name: cool
        pressure: -80 kPa
        until: set
        duration: 60 s
      - name: inflate
        pressure: 7 kPa
        duration: 2 s
      - name: release
        pressure: 7 kPa
        heaters: {strip: 1.5 W}
        until: released
        duration: 60 s
      - name: rest
        pressure: 0 kPa
        until: cooled
        until_temperature: 30 degC
        duration: 300 s
outputs: [seal_map, seal_width]
solver:
  seal: {load_radius: 20 mm}
