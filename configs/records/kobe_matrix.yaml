# The record of configs/inventory_verdict_matrix.csv (benchmarks/verdict_matrix.py, docs/tier2.md
# "The verdict matrix"): the fields of a config's ground_motion.record block, the file relative to this one.
#   reservoir-slosh screen configs/inventory_verdict_matrix.csv --out runs/matrix --record-config configs/records/kobe_matrix.yaml --tier2 all
file: RSN1106_KOBE_KJM000.AT2   # 1995 Kobe, JMA Kobe 000 (PEER NGA-West2 RSN1106; README.md here), as recorded (PGA 0.83 g)
window_s: [2.0, 12.0]           # the strong motion
