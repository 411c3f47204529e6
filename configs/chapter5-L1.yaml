title: "Swimmer L1 at 100 Hz: amplitude calibration (Fig 5-13) and bar-joint predictions against voltage (Fig 5-17)"
# The amplitudes at the five voltages come from the linear calibration through the two amplitudes the thesis
# gives (0.11 mm at 100 Vpp, 0.17 mm at 200 Vpp). The velocities measured for Fig 5-17 are only in the figure,
# so this run predicts without comparing (REPRODUCTION.md). The swimmer's dimensions and DMA are assumptions.
experiments:
  table: experiments/L1-100Hz.csv
  calibration: {table: experiments/L1-amplitudes.csv, through_origin: false}
models:
  - {name: "bar-joint CRFT, K = 94 (Fig 5-17)", command: bar2d, case: swimmers/L1.yaml}
curves: {points: 0}
