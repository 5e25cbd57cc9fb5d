# The example tameike (80 m at the surface, 4 m deep, 1:2.5 banks, 1 m freeboard) under a suite of
# eight horizontal records of five events (configs/records/README.md), each scaled to 0.3 g and
# combined by Eurocode 8 (7 or more records: the mean). docs/tier1.md "Record suites" works it:
#   reservoir-slosh assess configs/tameike_suite_ec8.yaml --out runs/suite            # Tier 1
#   reservoir-slosh assess configs/tameike_suite_ec8.yaml --tier 2 --out runs/suite2  # one SPH run per record
name: Example tameike (eight-record suite, EC8)
reservoir:
  surface_width: 80.0
  depth: 4.0
  slope: "1:2.5"
  freeboard: 1.0
  length: 150.0
ground_motion:
  suite_rule: ec8
  records:
    - {file: records/suite/AOM0170806140843.NS, format: knet, scale_to_pga_g: 0.3}
    - {file: records/suite/AOM0170806140843.EW, format: knet, scale_to_pga_g: 0.3}
    - {file: records/suite/AICH040010061330.NS2, format: knet, scale_to_pga_g: 0.3}
    - {file: records/suite/AICH040010061330.EW2, format: knet, scale_to_pga_g: 0.3}
    - {file: records/RSN1106_KOBE_KJM000.AT2, format: at2, scale_to_pga_g: 0.3}
    - {file: records/suite/RSN1106_KOBE_KJM090.AT2, format: at2, scale_to_pga_g: 0.3}
    - {file: records/suite/elcentro1940_NS_g.dat, format: columns, units: g, time_column: 0, column: 1, scale_to_pga_g: 0.3}
    - {file: records/mexico1985_SCT_t_NS_EW_V_g.txt, format: columns, units: g, time_column: 0, column: 2, window_s: [25.0, 85.0], baseline: 1, scale_to_pga_g: 0.3}
analysis:
  modes: 3
  damping: 0.005
