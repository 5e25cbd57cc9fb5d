# The site accelerogram of configs/inventory_tier2.csv for Tier 2 in a screen (docs/screening.md):
# the fields of a config's ground_motion.record block, the file relative to this one.
#   reservoir-slosh screen configs/inventory_tier2.csv --out runs/t2 --record-config configs/records/kobe_tier2.yaml
file: RSN1106_KOBE_KJM000.AT2   # 1995 Kobe, JMA Kobe 000 (PEER NGA-West2 RSN1106; README.md here)
window_s: [2.0, 12.0]           # the strong motion
scale_to_pga_g: 0.5
