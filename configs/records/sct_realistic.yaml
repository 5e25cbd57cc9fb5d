# The site accelerogram of configs/inventory_realistic.csv for Tier 2 in a screen (docs/swe.md, "Model selection"):
# the example tameike's record, 60 s of 1985 Mexico City SCT EW at 0.4 g; the file relative to this one.
#   reservoir-slosh screen configs/inventory_realistic.csv --out runs/real --record-config configs/records/sct_realistic.yaml --tier2 all
file: mexico1985_SCT_t_NS_EW_V_g.txt
format: columns
units: g
time_column: 0
column: 2              # EW
window_s: [25.0, 85.0] # the strong motion (Arias 5-95 %: 39.7-76.5 s)
baseline: 1
scale_to_pga_g: 0.4
