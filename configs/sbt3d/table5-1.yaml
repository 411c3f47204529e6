title: "Table 5-1 with every model side by side: experiment, 1D RFT, bar-joint RFT, CRFT, the thesis's FSI, afms's 2D FSI, 3D slender-body"
# Rows: configs/experiments/kaynak-table5-1.csv (Kaynak et al.'s measured velocities and the thesis's FSI
# column, fluid 20 Pa s). Models, each at the rows' head amplitudes (y0a = 12 ... 40 um):
# - Chapter 3's setting (a heaved root, mu = 1 Pa s, gamma = 5), the same swimmer three ways: the 1D beam
#   (RFT, Fig 3-30), the bar-joint swimmer with RFT, and with 3D nonlocal slender-body hydrodynamics;
# - the thesis's FSI setting (a head force solved for each y0a, fluid 20 Pa s): CRFT with the one K fitted to
#   the thesis's FSI column, afms's own 2D FSI (plane strain, the thesis's box), and the 3D slender-body model.
# REPRODUCTION.md, issue #17, has the table and note N. Run with `make sbt3d` (about 15 min on 2 cores).
experiments:
  table: ../experiments/kaynak-table5-1.csv
models:
  - {name: "1D beam, RFT (Chapter 3)", command: beam1d, case: ../swimmers/sec3-9-kaynak.yaml}
  - {name: "bar-joint, RFT, heaved, 1 Pa s", command: bar2d, case: ../swimmers/kaynak-sbt3d.yaml,
     set: {drag.model: rft}}
  - {name: "bar-joint, 3D SBT, heaved, 1 Pa s", command: bar2d, case: ../swimmers/kaynak-sbt3d.yaml}
  - {name: "bar-joint CRFT, K fitted to the thesis's FSI, 20 Pa s", command: bar2d, case: ../swimmers/kaynak-bar2d.yaml,
     K: {fit: ../fsi/table5-1.yaml}}
  - {name: "afms 2D FSI (stokes2d), 20 Pa s", command: bar2d, case: ../swimmers/kaynak-stokes2d.yaml}
  - {name: "bar-joint, 3D SBT, force-driven, 20 Pa s", command: bar2d, case: ../swimmers/kaynak-sbt3d-fsi.yaml}
curves: {points: 0}  # the rows only (a stokes2d curve point costs a minute)
