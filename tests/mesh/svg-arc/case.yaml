# An Inkscape-style drawing: a circle outline of four arcs, a half-ring heater whose
# electrodes start on the vertices where its arcs begin and end (26 and 70 mm), given
# in mm in this file: x * 0.001 (the SVG) and x / 1000 (here) differ by 3.5e-18 m.
schema: 1
name: svg-arc
geometry:
  units: mm
  outline:
    shape: svg
    file: pattern.svg
    id: outline
    seal_width: 5 mm
  heaters:
    - name: ring
      side: top
      shape: svg
      file: pattern.svg
      id: ring
      electrodes:
        - {name: a, segment: [[70, -50], [74, -50]]}
        - {name: b, segment: [[30, -50], [26, -50]]}
mesh:
  size_max: 3 mm
  size_min: 1 mm
  grading: 6 mm
stages:
  - name: seal
    pressure: -80 kPa
    heaters: {ring: 3 W}
    duration: 5 s
