# The example tameike (80 m at the surface, 4 m deep, 1:2.5 banks, 1 m freeboard) under the
# 1985 Mexico City SCT record (EW, soft clay, long-period content), 60 s of strong motion.
# The Tier 2 example: `reservoir-slosh assess configs/tameike_sct1985.yaml --tier 2 --out runs/tameike`.
name: Example tameike (Mexico City SCT 1985 EW)
reservoir:
  surface_width: 80.0
  depth: 4.0
  slope: "1:2.5"
  freeboard: 1.0
  length: 150.0
  crest_width: 3.0         # m; water that crosses the crest has overflowed
ground_motion:
  record:
    file: records/mexico1985_SCT_t_NS_EW_V_g.txt
    format: columns
    units: g
    time_column: 0
    column: 2              # EW
    window_s: [25.0, 85.0] # the strong motion (Arias 5-95 %: 39.7-76.5 s)
    baseline: 1
    scale_to_pga_g: 0.4    # scaled from 0.171 g: a strong Level 2 motion on this site
analysis:
  modes: 3
  damping: 0.005
tier2:
  checkpoint_interval_s: 30
