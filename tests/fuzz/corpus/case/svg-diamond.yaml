schema: 1
name: svg-diamond
description: >
  The 28 x 28 mm diamond of the bending actuator drawn in Inkscape (pattern.svg, layers
  "outline" and "heater", millimetre page 120 x 60 mm). SVG y points down; r2i2 reads
  y_up = -y_svg, so the page's centre (60, 30) mm becomes (60, -30) mm here.
geometry:
  units: mm
  outline:
    shape: svg
    file: pattern.svg
    id: outline               # the layer's label
    seal_width: 5 mm
  heaters:
    - name: diamond
      side: top
      shape: svg
      file: pattern.svg
      id: diamond             # the path's id
      electrodes:
        - {name: east,  segment: [[74, -30], [71.5, -30]]}
        - {name: west,  segment: [[46, -30], [48.5, -30]]}
mesh:
  size_max: 3 mm
  size_min: 0.75 mm
  grading: 6 mm
stages:
  - name: seal
    pressure: -80 kPa
    heaters: {diamond: 3 W}
    duration: 30 s
outputs: [seal_width]
