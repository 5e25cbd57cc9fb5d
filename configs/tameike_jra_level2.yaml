# A typical Japanese irrigation pond (tameike): 80 m wide at the surface, 4 m deep,
# 1:2.5 earth banks, 1 m freeboard, under the JRA Level 2 Type I spectrum (ground II).
# Every field, unit, default and range: docs/config.md.
name: Example tameike (JRA Level 2 Type I)
reservoir:
  surface_width: 80.0      # m, free-surface width at still water
  depth: 4.0               # m
  slope: "1:2.5"           # 1 vertical : 2.5 horizontal (theta = 68.2 deg from vertical)
  freeboard: 1.0           # m, crest above still water
  length: 150.0            # m, along the embankment
ground_motion:
  spectrum:
    type: jra
    level: 2-I             # Level 2 Type I (plate-boundary, long duration)
    ground: II
    zone: A
analysis:
  modes: 3
  damping: 0.005           # 0.5 % of critical, the sloshing convention
  mode_method: exact
  combination: srss
