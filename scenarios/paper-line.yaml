# paper-line: the test of Hermann et al. (Sensors 2023, section 4.2).
# A ceiling PTZ camera about 7 m above the floor near the middle of the hall,
# 5 landmarks at about 3 m on the walls and columns (facing into the hall),
# 8 facilities aligned on a reference line parallel to the plant's Y axis,
# 2.5 m apart, all at yaw 180 deg, each with a 100 mm tagStandard52h13 measure
# mark lying face-up on top. Lengths in metres, angles in degrees
# (docs/plant-file.md).
name: Paper test line (Hermann et al. 2023, section 4.2)
hall:
  name: Test hall
  length: 30
  width: 20
  height: 8
  columns:
    - {id: C1, x: 10, y: 6.5, size: [0.4, 0.4]}
    - {id: C2, x: 20, y: 6.5, size: [0.4, 0.4]}
    - {id: C3, x: 10, y: 13.5, size: [0.4, 0.4]}
    - {id: C4, x: 20, y: 13.5, size: [0.4, 0.4]}
camera:
  uri: "sim:"
  profile: ""
  approximate_position: {x: 15, y: 10, z: 7}
markers:
  family: tagStandard52h13
  size: 0.1
  edge: outer
landmarks:
  # Vertical tags, +y up, the face looking into the hall (normal_yaw_deg).
  - {id: L1 west wall, tag_id: 0, x: 0.0, y: 11.8, z: 3.02, survey_sigma: 0.003, facing: wall, normal_yaw_deg: 0}
  - {id: L2 south wall, tag_id: 1, x: 22.4, y: 0.0, z: 2.95, survey_sigma: 0.003, facing: wall, normal_yaw_deg: 90}
  - {id: L3 east wall, tag_id: 2, x: 30.0, y: 15.3, z: 3.08, survey_sigma: 0.003, facing: wall, normal_yaw_deg: 180}
  - {id: L4 column C1, tag_id: 3, x: 10.2, y: 6.5, z: 3.0, survey_sigma: 0.003, facing: wall, normal_yaw_deg: 0}
  - {id: L5 column C4, tag_id: 4, x: 19.8, y: 13.5, z: 2.97, survey_sigma: 0.003, facing: wall, normal_yaw_deg: 180}
facilities:
  # The reference line x = 13.5 m; origins 2.5 m apart in Y; yaw 180 deg.
  # Box origin [0, 0, 0]: the facility origin is the centre of the box's bottom face.
  - id: F1
    name: Work table 1
    kind: table
    tag_id: 10
    marker: {x: 0.4, y: 0.2, z: 0.9, yaw_deg: 0}
    box: {size: [1.6, 0.8, 0.9], origin: [0, 0, 0]}
    expected_pose: {x: 13.5, y: 1.75, yaw_deg: 180}
  - id: F2
    name: Conveyor segment
    kind: conveyor
    tag_id: 11
    marker: {x: 0.6, y: -0.15, z: 0.95, yaw_deg: 0}
    box: {size: [2.0, 0.6, 0.95], origin: [0, 0, 0]}
    expected_pose: {x: 13.5, y: 4.25, yaw_deg: 180}
  - id: F3
    name: Assembly station
    kind: table
    tag_id: 12
    marker: {x: 0.5, y: 0.3, z: 1.0, yaw_deg: 90}
    box: {size: [1.4, 1.0, 1.0], origin: [0, 0, 0]}
    expected_pose: {x: 13.5, y: 6.75, yaw_deg: 180}
  - id: F4
    name: Tool trolley
    kind: trolley
    tag_id: 13
    marker: {x: 0.0, y: 0.0, z: 1.05, yaw_deg: 0}
    box: {size: [0.8, 0.6, 1.05], origin: [0, 0, 0]}
    expected_pose: {x: 13.5, y: 9.25, yaw_deg: 180}
  - id: F5
    name: Quality check
    kind: quality-check
    tag_id: 14
    marker: {x: -0.3, y: 0.25, z: 1.1, yaw_deg: 0}
    box: {size: [1.2, 0.8, 1.1], origin: [0, 0, 0]}
    expected_pose: {x: 13.5, y: 11.75, yaw_deg: 180}
  - id: F6
    name: Packing table
    kind: packing
    tag_id: 15
    marker: {x: 0.5, y: 0.0, z: 0.9, yaw_deg: 180}
    box: {size: [1.8, 0.9, 0.9], origin: [0, 0, 0]}
    expected_pose: {x: 13.5, y: 14.25, yaw_deg: 180}
  - id: F7
    name: Roller conveyor
    kind: conveyor
    tag_id: 16
    marker: {x: 0.7, y: 0.1, z: 0.85, yaw_deg: 0}
    box: {size: [2.0, 0.7, 0.85], origin: [0, 0, 0]}
    expected_pose: {x: 13.5, y: 16.75, yaw_deg: 180}
  - id: F8
    name: Work table 2
    kind: table
    tag_id: 17
    marker: {x: 0.4, y: -0.2, z: 0.9, yaw_deg: 0}
    box: {size: [1.6, 0.8, 0.9], origin: [0, 0, 0]}
    expected_pose: {x: 13.5, y: 19.25, yaw_deg: 180}
simulation:
  seed: 42
  # A real hall: a finished floor within 85 % of DIN 18202 Table 3 row 3's limits
  # (the plant file above states row 3, nothing surveyed).
  floor: {tolerance: din18202-row3, seed: 42, fill: 0.85}
  # Hanging 7 m up near the middle; a small mounting tilt (~0.8 deg) and a
  # non-trivial yaw of pan 0. roll 180 = looking down (C's +z down).
  camera: {x: 15.12, y: 10.07, z: 7.03, roll_deg: 179.4, pitch_deg: 0.55, yaw_deg: 37.5}
  # As placed along the string: a few millimetres and tenths of a degree off.
  facilities:
    F1: {x: 13.503, y: 1.748, yaw_deg: 180.2}
    F2: {x: 13.498, y: 4.252, yaw_deg: 179.7}
    F3: {x: 13.501, y: 6.747, yaw_deg: 180.4}
    F4: {x: 13.496, y: 9.254, yaw_deg: 179.9}
    F5: {x: 13.502, y: 11.751, yaw_deg: 180.1}
    F6: {x: 13.505, y: 14.246, yaw_deg: 179.6}
    F7: {x: 13.499, y: 16.753, yaw_deg: 180.3}
    F8: {x: 13.497, y: 19.249, yaw_deg: 179.8}
  # mechanics and imaging: the paper's figures (plant.h defaults).
