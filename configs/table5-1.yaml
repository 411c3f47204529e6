title: "Table 5-1: Kaynak et al.'s measured velocities against the 1D beam, the bar-joint model and the thesis's FSI"
# Rows: configs/experiments/kaynak-table5-1.csv (measured and FSI columns of Table 5-1). Models:
# - the 1D beam with the Sec 3.9 swimmer (mu = 1 Pa s, gamma = 5), tapered and uniform, as in Fig 3-30;
# - the bar-joint CRFT model in the thesis's FSI setting (fluid 20 Pa s, afms's assumed swimmer), with the one
#   K that afms fitk fits to the five FSI velocities (configs/fsi/table5-1.yaml, run or answered from runs/).
experiments:
  table: experiments/kaynak-table5-1.csv
models:
  - {name: "1D beam, lambda = 0.9", command: beam1d, case: swimmers/sec3-9-kaynak.yaml}
  - {name: "1D beam, lambda = 0", command: beam1d, case: swimmers/sec3-9-kaynak.yaml, set: {flagellum.taper: 0}}
  - {name: "bar-joint CRFT, K fitted to the FSI", command: bar2d, case: swimmers/kaynak-bar2d.yaml,
     K: {fit: fsi/table5-1.yaml}}
curves: {points: 7, range: [10 um, 40 um]}
