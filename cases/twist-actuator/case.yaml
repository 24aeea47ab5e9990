schema: 1
name: twist-actuator
description: >
  The paper's long reconfigurable actuator (Sec. III, Fig. 4A): one continuous fabric
  heater on each side whose trace narrows to 2 mm along three legs at +45 deg (top, heater
  'right') or -45 deg (bottom, 'left', the plan-view mirror image) and widens to 8 mm on
  the returns between them, so the narrow legs dissipate about 16 times the power per
  area of the wide returns and seal while the returns do not. The legs cross 44 of the
  chamber's 50 mm (y = -22..22 mm), so their seals cut the tube into diagonal cells.
  Sealing the top legs makes the inflated actuator twist one way, the bottom legs the
  other; releasing them gives back the out-of-plane inflation. The paper gives no
  dimensions: 300 x 60 mm and the trace layout are assumed. Stages: form the seals of
  'right' at 7 W under vacuum, cool until set, inflate to 7 kPa (twist), reheat at 7 W
  while inflated until released (back to out-of-plane). For the other hand, drive 'left'
  in 'form' and 'release' (README).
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
      points: [[-94, -22], [-86, -22], [-42, 22], [-32, 22], [-32, -22], [-22, -22], [22, 22], [32, 22], [32, -22], [42, -22], [86, 22], [94, 22]]
      widths: [2 mm, 2 mm, 2 mm, 8 mm, 8 mm, 2 mm, 2 mm, 8 mm, 8 mm, 2 mm, 2 mm, 2 mm]
      electrodes:
        - {name: a, segment: [[-94, -22.9], [-94, -21.1]]}
        - {name: b, segment: [[94, 21.1], [94, 22.9]]}
    - name: left
      side: bottom
      shape: trace
      points: [[-94, 22], [-86, 22], [-42, -22], [-32, -22], [-32, 22], [-22, 22], [22, -22], [32, -22], [32, 22], [42, 22], [86, -22], [94, -22]]
      widths: [2 mm, 2 mm, 2 mm, 8 mm, 8 mm, 2 mm, 2 mm, 8 mm, 8 mm, 2 mm, 2 mm, 2 mm]
      electrodes:
        - {name: a, segment: [[-94, 21.1], [-94, 22.9]]}
        - {name: b, segment: [[94, -22.9], [94, -21.1]]}
mesh:
  size_max: 5 mm
  size_min: 1 mm
  grading: 6 mm
stages:
  - name: form
    pressure: -80 kPa
    heaters: {right: 7 W}
    duration: 25 s            # about the shortest that sets every leg at 7 W (2.5 mm mean; 20 s: 0.9 mm with gaps)
  - name: cool
    pressure: -80 kPa
    until: set
    duration: 60 s
  - name: twist
    pressure: 7 kPa
    until: converged
    duration: 1 s
  - name: release
    pressure: 7 kPa
    heaters: {right: 7 W}
    until: released
    duration: 30 s
  - name: untwist             # the released actuator inflates out of plane again
    pressure: 7 kPa
    until: converged
    duration: 1 s
outputs: [seal_map, seal_width, twist_angle, bend_angle]
solver:
  seal: {load_radius: 16 mm}   # W/pi for the 50 mm wide chamber
  membrane:
    ramp_time: 2 ms           # the bend cases' settings (docs/membrane.md)
    mass_scaling: 1 us
    imperfection: 2 mm        # the seeded bow (both sheets up) is the model's only top/bottom
                              # asymmetry while heater_laminate is off (the default), so it
                              # picks the twist's sense; 0.2 mm loses to the mesh's own
                              # asymmetry on these meshes. With heater_laminate: on both
                              # heaters twist the same way, as the layout's symmetry demands (README)
    residual_tol: 1e-6
    energy_tol: 1e-8
    max_steps: 400000
