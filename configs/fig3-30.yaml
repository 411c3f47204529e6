title: "Fig 3-30: the 1D beam model against Kaynak et al.'s experiments (Table 5-1, right column), gamma = 5"
# The Sec 3.9 swimmer, tapered (lambda = 0.9) and uniform (lambda = 0), against the measured velocities; the
# thesis: lambda = 0.9 'adequately match[es]', lambda = 0 shows 'very poor agreement'. The model alone, scanned
# over amplitude, is configs/fig3-30-model.yaml (afms beam1d).
experiments:
  table: experiments/kaynak-table5-1.csv
models:
  - {name: "lambda = 0.9", command: beam1d, case: swimmers/sec3-9-kaynak.yaml}
  - {name: "lambda = 0 (uniform)", command: beam1d, case: swimmers/sec3-9-kaynak.yaml, set: {flagellum.taper: 0}}
curves: {points: 31, range: [10 um, 40 um]}
