schema: 1
name: twist-actuator
description: >
  The paper's long reconfigurable actuator (Sec. III, Fig. 4A): one continuous fabric
  heater on each side whose trace narrows to 2 mm along four legs at +45 deg (top, heater
  'right') or -45 deg (bottom, 'left', the mirror image) and widens to 8 mm between
  them, so the narrow legs dissipate about 16 times the power per area of the wide
  returns and seal while the returns do not. Sealing the top legs makes the inflated
  actuator twist one way, the bottom legs the other; releasing them gives back the
  out-of-plane inflation. The paper gives no dimensions: 300 x 60 mm is assumed.
  Stages: form the right-handed seals at 7 W under vacuum, cool until set, inflate to
  7 kPa (twist), reheat at 7 W while inflated until released (back to out-of-plane).
geometry:
  units: mm
  outline:
    shape: rectangle
    size: [300, 60]
    seal_width: 5 mm
  inlet:
    at: [-147.5, 0]
  heaters:
    - name: right
      side: top
      shape: trace
      points: [[-100, -12], [-92, -12], [-68, 12], [-58, 12], [-58, -12], [-48, -12], [-24, 12], [-14, 12], [-14, -12], [-4, -12], [20, 12], [30, 12], [30, -12], [40, -12], [64, 12], [74, 12], [74, -12], [82, -12]]
      widths: [2 mm, 2 mm, 2 mm, 8 mm, 8 mm, 2 mm, 2 mm, 8 mm, 8 mm, 2 mm, 2 mm, 8 mm, 8 mm, 2 mm, 2 mm, 8 mm, 8 mm, 2 mm]
      electrodes:
        - {name: a, segment: [[-100, -12.9], [-100, -11.1]]}
        - {name: b, segment: [[82, -12.9], [82, -11.1]]}
    - name: left
      side: bottom
      shape: trace
      points: [[-100, 12], [-92, 12], [-68, -12], [-58, -12], [-58, 12], [-48, 12], [-24, -12], [-14, -12], [-14, 12], [-4, 12], [20, -12], [30, -12], [30, 12], [40, 12], [64, -12], [74, -12], [74, 12], [82, 12]]
      widths: [2 mm, 2 mm, 2 mm, 8 mm, 8 mm, 2 mm, 2 mm, 8 mm, 8 mm, 2 mm, 2 mm, 8 mm, 8 mm, 2 mm, 2 mm, 8 mm, 8 mm, 2 mm]
      electrodes:
        - {name: a, segment: [[-100, 11.1], [-100, 12.9]]}
        - {name: b, segment: [[82, 11.1], [82, 12.9]]}
mesh:
  size_max: 5 mm
  size_min: 1 mm
  grading: 6 mm
stages:
  - name: form
    pressure: -80 kPa
    heaters: {right: 7 W}
    duration: 15 s
  - name: cool
    pressure: -80 kPa
    until: set
    duration: 60 s
  - name: twist
    pressure: 7 kPa
    duration: 1 s
  - name: release
    pressure: 7 kPa
    heaters: {right: 7 W}
    until: released
    duration: 30 s
outputs: [seal_map, seal_width]
solver:
  seal: {load_radius: 16 mm}   # W/pi for the 50 mm wide chamber
