# A concrete wastewater treatment basin (30 m bed, 5 m deep, 1:0.5 walls, 0.6 m freeboard)
# under the 1995 Kobe JMA record (000 component along the section axis).
name: Concrete treatment basin (Kobe JMA 000)
reservoir:
  bottom_width: 30.0
  depth: 5.0
  slope: "1:0.5"
  freeboard: 0.6
  length: 60.0
ground_motion:
  record:
    file: records/RSN1106_KOBE_KJM000.AT2
    baseline: 0
analysis:
  modes: 3
  damping: 0.005
