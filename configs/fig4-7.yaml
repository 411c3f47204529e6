# Fig 4-7 (Sec 4.5): convergence of the bar-joint model in the number of bars N = 2-60, for the Sec 4.5
# swimmer (configs/sec4-5.yaml: the Fig 3-30 swimmer, F_a solved for y0a = 20 um at each N). V_ave is the
# head's displacement in the fifth period times f. Thesis: V_ave increases with N and levels off (with
# fluctuations) above N = 20 at ~260 um/s, against ~350 um/s from Chapter 3's 1D model.
title: "Fig 4-7: V_ave against the number of bars N"
command: bar2d
base: sec4-5.yaml
axes:
  - {parameter: numerics.bars, values: [2, 3, 4, 5, 6, 8, 10, 12, 15, 20, 25, 30, 35, 40, 45, 50, 55, 60]}
report:
  - {kind: lines, x: numerics.bars, value: V_ave_um_s}
