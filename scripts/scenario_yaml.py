"""The plant-file text the scenario generators (gen-large-hall.py,
gen-plant-site.py) share: numbers as the files write them, the hall with its
columns, the markers, landmarks, one facility's entry and the simulation's
true facility poses (docs/plant-file.md). Python standard library only."""


def fmt(v):
    """A number with at most 4 decimals, no trailing zeros, never "-0"."""
    s = f"{v:.4f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def write_hall(w, name, length, width, height, columns, column_size):
    w("hall:")
    w(f"  name: {name}")
    w(f"  length: {fmt(length)}")
    w(f"  width: {fmt(width)}")
    w(f"  height: {fmt(height)}")
    w("  columns:")
    for i, (x, y) in enumerate(columns):
        w(f"    - {{id: C{i + 1}, x: {fmt(x)}, y: {fmt(y)}, size: [{column_size}, {column_size}]}}")


def write_markers(w, tag_size):
    w("markers:")
    w("  family: tagStandard52h13")
    w(f"  size: {tag_size}")
    w("  edge: outer")


def write_landmarks(w, landmarks):
    """landmarks: (id, x, y, z, normal_yaw_deg[, tilt_deg]), tag ids from 0."""
    w("landmarks:")
    for i, (lid, x, y, z, yaw, *tilt) in enumerate(landmarks):
        tilt_text = f", tilt_deg: {tilt[0]}" if tilt else ""
        w(f"  - {{id: {lid}, tag_id: {i}, x: {fmt(x)}, y: {fmt(y)}, z: {fmt(z)}, survey_sigma: 0.003, "
          f"facing: wall, normal_yaw_deg: {yaw}{tilt_text}}}")


def write_facility(w, fid, name, kind, tag_id, mark, marker_yaw, size, plan, stations=()):
    """One facility: mark (x, y, z) and size (l, w, h) in its frame, plan (x, y, yaw_deg);
    stations: lines written under `stations:`."""
    (mx, my, mz), (l, wd, h), (x, y, yaw) = mark, size, plan
    w(f"  - id: {fid}")
    w(f"    name: {name}")
    w(f"    kind: {kind}")
    w(f"    tag_id: {tag_id}")
    w(f"    marker: {{x: {fmt(mx)}, y: {fmt(my)}, z: {fmt(mz)}, yaw_deg: {marker_yaw}}}")
    w(f"    box: {{size: [{fmt(l)}, {fmt(wd)}, {fmt(h)}], origin: [0, 0, 0]}}")
    if stations:
        w("    stations:")
        for line in stations:
            w(f"      - {line}")
    w(f"    expected_pose: {{x: {fmt(x)}, y: {fmt(y)}, yaw_deg: {fmt(yaw)}}}")


def write_true_facilities(w, truth):
    """truth: (id, x, y, yaw_deg) of every facility, under `simulation:`."""
    w("  facilities:")
    for fid, x, y, yaw in truth:
        w(f"    {fid}: {{x: {fmt(x)}, y: {fmt(y)}, yaw_deg: {fmt(yaw)}}}")
