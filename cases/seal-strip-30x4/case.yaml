schema: 1
name: seal-strip-30x4
description: >
  The paper's reconfigurability test (Sec. II-B, Fig. 3D): a 60 mm square inflatable with
  a 30 x 4 mm copper-taffeta heater at its centre. One cycle: Joule heating under
  -80 kPa forms the seal, it cools under vacuum until it holds the inflation load,
  the actuator is inflated to 7 kPa, and heating again while inflated releases it.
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
  size_min: 0.25 mm
  grading: 6 mm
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
outputs: [seal_map, seal_width]
solver:
  seal: {load_radius: 20 mm}
