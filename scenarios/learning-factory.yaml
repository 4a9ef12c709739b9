# learning-factory: a realistic assembly area (25 x 18 x 6 m) with 20 facilities
# of mixed kinds, 4 columns, 7 landmarks and AMR stations. Goods-in racks in the
# north-west, pre-assembly tables in the west, a press and a robot cell in the
# middle, a conveyor along the south wall, assembly, quality check and packing in
# the east, outgoing racks in the south-east. The planned layout is in
# `expected_pose`; the true layout (simulation) differs by millimetres to a few
# centimetres, and the tool trolley TC1 was moved since the plan. Every mark
# sits where the camera sees it past the columns (`plantshadow plant check`
# warns about a hidden tag).
# Lengths in metres, angles in degrees (docs/plant-file.md).
name: Learning factory assembly area
hall:
  name: Hall B
  length: 25
  width: 18
  height: 6
  columns:
    - {id: C1, x: 8.33, y: 6, size: [0.5, 0.5]}
    - {id: C2, x: 16.67, y: 6, size: [0.5, 0.5]}
    - {id: C3, x: 8.33, y: 12, size: [0.5, 0.5]}
    - {id: C4, x: 16.67, y: 12, size: [0.5, 0.5]}
camera:
  uri: "sim:"
  profile: ""
  approximate_position: {x: 12.5, y: 9.0, z: 5.6}
markers:
  family: tagStandard52h13
  size: 0.1
  edge: outer
landmarks:
  - {id: LW1, tag_id: 0, x: 0.0, y: 5.0, z: 3.0, survey_sigma: 0.003, facing: wall, normal_yaw_deg: 0}
  - {id: LW2, tag_id: 1, x: 0.0, y: 13.5, z: 3.2, survey_sigma: 0.003, facing: wall, normal_yaw_deg: 0}
  - {id: LS1, tag_id: 2, x: 8.0, y: 0.0, z: 3.0, survey_sigma: 0.003, facing: wall, normal_yaw_deg: 90}
  - {id: LS2, tag_id: 3, x: 18.0, y: 0.0, z: 2.8, survey_sigma: 0.003, facing: wall, normal_yaw_deg: 90}
  # Tilted 20 deg upward on its bracket, toward the ceiling camera.
  - {id: LE1, tag_id: 4, x: 25.0, y: 6.5, z: 3.0, survey_sigma: 0.003, facing: wall, normal_yaw_deg: 180, tilt_deg: 20}
  - {id: LN1, tag_id: 5, x: 12.0, y: 18.0, z: 3.1, survey_sigma: 0.003, facing: wall, normal_yaw_deg: -90}
  # On the west face of column C4.
  - {id: LC4, tag_id: 6, x: 16.42, y: 12.0, z: 2.5, survey_sigma: 0.003, facing: wall, normal_yaw_deg: 180}
facilities:
  - id: RK1
    name: Goods-in rack 1
    kind: rack
    tag_id: 20
    marker: {x: 1.08, y: 0.47, z: 2.5, yaw_deg: 0}
    box: {size: [2.7, 1.1, 2.5], origin: [0, 0, 0]}
    stations:
      - {id: RK1-pick, kind: source, x: 0, y: -1.1, yaw_deg: 90}
    expected_pose: {x: 2.0, y: 16.5, yaw_deg: 0}
  - id: RK2
    name: Goods-in rack 2
    kind: rack
    tag_id: 21
    marker: {x: -1.0, y: 0.3, z: 2.5, yaw_deg: 0}
    box: {size: [2.7, 1.1, 2.5], origin: [0, 0, 0]}
    stations:
      - {id: RK2-pick, kind: source, x: 0, y: -1.1, yaw_deg: 90}
    expected_pose: {x: 5.0, y: 16.5, yaw_deg: 0}
  - id: SH1
    name: Small-parts shelf
    kind: shelf
    tag_id: 22
    marker: {x: 0.5, y: 0.0, z: 2.0, yaw_deg: 0}
    box: {size: [1.8, 0.6, 2.0], origin: [0, 0, 0]}
    expected_pose: {x: 0.6, y: 9.0, yaw_deg: 90}
  - id: CNC1
    name: Milling machine
    kind: machine
    tag_id: 23
    marker: {x: 0.6, y: -0.5, z: 2.1, yaw_deg: 0}
    box: {size: [2.2, 1.8, 2.1], origin: [0, 0, 0]}
    stations:
      - {id: CNC1-load, kind: both, x: 0, y: -1.5, yaw_deg: 90}
    expected_pose: {x: 4.0, y: 12.0, yaw_deg: 0}
  - id: WT1
    name: Pre-assembly table 1
    kind: table
    tag_id: 24
    marker: {x: 0.13, y: 0.32, z: 0.9, yaw_deg: 0}
    box: {size: [1.6, 0.8, 0.9], origin: [0, 0, 0]}
    expected_pose: {x: 3.0, y: 3.0, yaw_deg: 0}
  - id: WT2
    name: Pre-assembly table 2
    kind: table
    tag_id: 25
    marker: {x: 0.5, y: 0.2, z: 0.9, yaw_deg: 0}
    box: {size: [1.6, 0.8, 0.9], origin: [0, 0, 0]}
    expected_pose: {x: 3.0, y: 5.5, yaw_deg: 0}
  - id: WT3
    name: Pre-assembly table 3
    kind: table
    tag_id: 26
    marker: {x: 0.24, y: 0.03, z: 0.9, yaw_deg: 0}
    box: {size: [1.6, 0.8, 0.9], origin: [0, 0, 0]}
    expected_pose: {x: 6.0, y: 3.0, yaw_deg: 90}
  - id: WT4
    name: Kitting table
    kind: table
    tag_id: 27
    marker: {x: -0.5, y: 0.1, z: 0.9, yaw_deg: 90}
    box: {size: [1.6, 0.8, 0.9], origin: [0, 0, 0]}
    stations:
      - {id: WT4-kit, kind: source, x: 0, y: 0.9, yaw_deg: -90}
    expected_pose: {x: 6.0, y: 7.5, yaw_deg: 180}
  - id: WT5
    name: Screwing station
    kind: table
    tag_id: 28
    marker: {x: 0.4, y: 0.0, z: 0.95, yaw_deg: 0}
    box: {size: [1.6, 0.8, 0.95], origin: [0, 0, 0]}
    expected_pose: {x: 10.5, y: 10.0, yaw_deg: 45}
  - id: CV1
    name: Belt conveyor (south)
    kind: conveyor
    tag_id: 29
    # The facility origin is the conveyor's infeed end; the belt runs along +x.
    marker: {x: 0.3, y: 0.0, z: 0.85, yaw_deg: 0}
    box: {size: [4.0, 0.6, 0.85], origin: [2.0, 0, 0]}
    stations:
      - {id: CV1-in, kind: target, x: -0.6, y: 0, yaw_deg: 0}
      - {id: CV1-out, kind: source, x: 4.6, y: 0, yaw_deg: 180}
    expected_pose: {x: 10.5, y: 3.0, yaw_deg: 0}
  - id: CV2
    name: Roller conveyor (east)
    kind: conveyor
    tag_id: 30
    marker: {x: 1.13, y: -0.22, z: 0.85, yaw_deg: 0}
    box: {size: [3.0, 0.6, 0.85], origin: [1.5, 0, 0]}
    expected_pose: {x: 19.5, y: 3.5, yaw_deg: 90}
  - id: PR1
    name: Hydraulic press
    kind: press
    tag_id: 31
    marker: {x: 0.4, y: 0.3, z: 2.6, yaw_deg: 0}
    box: {size: [1.8, 1.5, 2.6], origin: [0, 0, 0]}
    stations:
      - {id: PR1-feed, kind: both, x: 0, y: -1.3, yaw_deg: 90}
    expected_pose: {x: 12.5, y: 7.5, yaw_deg: 0}
  - id: RC1
    name: Robot welding cell
    kind: robot-cell
    tag_id: 32
    marker: {x: 1.0, y: 0.8, z: 2.2, yaw_deg: 0}
    box: {size: [2.5, 2.0, 2.2], origin: [0, 0, 0]}
    expected_pose: {x: 16.0, y: 9.3, yaw_deg: 0}
  - id: AS1
    name: Final assembly 1
    kind: table
    tag_id: 33
    marker: {x: 0.6, y: 0.3, z: 0.95, yaw_deg: 0}
    box: {size: [2.0, 1.0, 0.95], origin: [0, 0, 0]}
    stations:
      - {id: AS1-supply, kind: target, x: 0, y: 1.1, yaw_deg: -90}
    expected_pose: {x: 12.5, y: 14.5, yaw_deg: 180}
  - id: AS2
    name: Final assembly 2
    kind: table
    tag_id: 34
    marker: {x: 0.6, y: 0.3, z: 0.95, yaw_deg: 0}
    box: {size: [2.0, 1.0, 0.95], origin: [0, 0, 0]}
    stations:
      - {id: AS2-supply, kind: target, x: 0, y: 1.1, yaw_deg: -90}
    expected_pose: {x: 16.0, y: 14.5, yaw_deg: 180}
  - id: QC1
    name: Quality check
    kind: quality-check
    tag_id: 35
    marker: {x: -0.4, y: 0.3, z: 1.1, yaw_deg: 0}
    box: {size: [1.5, 1.0, 1.1], origin: [0, 0, 0]}
    stations:
      - {id: QC1-dock, kind: both, x: 0, y: -1.1, yaw_deg: 90}
    expected_pose: {x: 20.5, y: 10.0, yaw_deg: -90}
  - id: PK1
    name: Packing station
    kind: packing
    tag_id: 36
    marker: {x: 0.7, y: -0.3, z: 0.9, yaw_deg: 0}
    box: {size: [2.0, 1.2, 0.9], origin: [0, 0, 0]}
    stations:
      - {id: PK1-out, kind: source, x: 1.6, y: 0, yaw_deg: 180}
    expected_pose: {x: 21.5, y: 14.5, yaw_deg: 0}
  - id: RK3
    name: Outgoing goods rack
    kind: rack
    tag_id: 37
    marker: {x: 1.08, y: 0.04, z: 2.5, yaw_deg: 0}
    box: {size: [2.7, 1.1, 2.5], origin: [0, 0, 0]}
    stations:
      - {id: RK3-drop, kind: target, x: 0, y: 1.2, yaw_deg: -90}
    expected_pose: {x: 22.8, y: 2.0, yaw_deg: 0}
  - id: CH1
    name: AMR charger
    kind: charger
    tag_id: 38
    marker: {x: 0.0, y: 0.0, z: 0.5, yaw_deg: 0}
    box: {size: [0.6, 0.4, 0.5], origin: [0, 0, 0]}
    stations:
      - {id: CH1-charge, kind: both, x: 0.7, y: 0, yaw_deg: 180}
    expected_pose: {x: 24.4, y: 9.0, yaw_deg: 180}
  - id: TC1
    name: Tool trolley
    kind: trolley
    tag_id: 39
    marker: {x: 0.0, y: 0.0, z: 1.0, yaw_deg: 0}
    box: {size: [0.8, 0.5, 1.0], origin: [0, 0, 0]}
    expected_pose: {x: 9.5, y: 15.5, yaw_deg: 30}
# The AMRs that serve the stations (docs/plant-file.md): every station is
# checked for width/2 + safety_margin of clearance, and the route graph in
# stations.lif.json and route_graph.geojson runs where the AMR keeps it.
amr: {width: 0.6, length: 0.9, safety_margin: 0.1}
simulation:
  seed: 7
  # A real hall: a finished floor within 85 % of DIN 18202 Table 3 row 3's limits
  # (the plant file above states row 3, nothing surveyed).
  floor: {tolerance: din18202-row3, seed: 7, fill: 0.85}
  # 0.4 m below the ceiling; roll/pitch off level by ~0.9 deg, pan 0 toward -57 deg.
  camera: {x: 12.41, y: 9.23, z: 5.6, roll_deg: 179.25, pitch_deg: -0.62, yaw_deg: -57.3}
  facilities:
    RK1: {x: 2.012, y: 16.493, yaw_deg: 0.3}
    RK2: {x: 4.995, y: 16.506, yaw_deg: -0.2}
    SH1: {x: 0.604, y: 9.017, yaw_deg: 90.6}
    CNC1: {x: 4.003, y: 11.998, yaw_deg: 0.1}
    WT1: {x: 3.021, y: 2.988, yaw_deg: 1.2}
    WT2: {x: 2.985, y: 5.514, yaw_deg: -0.8}
    WT3: {x: 6.011, y: 3.006, yaw_deg: 91.5}
    WT4: {x: 5.992, y: 7.523, yaw_deg: 178.9}
    WT5: {x: 10.518, y: 9.981, yaw_deg: 46.1}
    CV1: {x: 10.502, y: 3.004, yaw_deg: 0.15}
    CV2: {x: 19.497, y: 3.508, yaw_deg: 89.8}
    PR1: {x: 12.5, y: 7.5, yaw_deg: 0.0}
    RC1: {x: 16.004, y: 9.296, yaw_deg: -0.1}
    AS1: {x: 12.526, y: 14.487, yaw_deg: 181.0}
    AS2: {x: 15.981, y: 14.509, yaw_deg: 179.4}
    QC1: {x: 20.493, y: 10.012, yaw_deg: -89.5}
    PK1: {x: 21.534, y: 14.476, yaw_deg: 1.6}
    RK3: {x: 22.797, y: 2.003, yaw_deg: 0.2}
    CH1: {x: 24.396, y: 9.001, yaw_deg: 180.0}
    TC1: {x: 10.35, y: 15.9, yaw_deg: 72.0}
  imaging:
    noise_sigma: 2.5
