# afms make targets. `make chapter3` reruns every Chapter 3 case file (answered from runs/ when done).
PYTHON ?= python3
AFMS ?= afms

.PHONY: install test test-slow chapter3 reproduce3 chapter4 reproduce4 chapter5 reproduce5 fsi2d fsi2d-studies fsi2d-k reproduce-k sbt3d bench clean-runs

install:
	$(PYTHON) -m pip install -e '.[test]'

test:
	$(PYTHON) -m pytest

test-slow:
	$(PYTHON) -m pytest -m slow

chapter3:
	$(AFMS) head configs/table3-1.yaml
	$(AFMS) head configs/fig3-7.yaml
	$(AFMS) head configs/fig3-8.yaml
	$(AFMS) beam1d configs/quickstart.yaml
	$(AFMS) beam1d configs/table3-3-initial.yaml
	$(AFMS) beam1d configs/fig3-11.yaml
	$(AFMS) beam1d configs/fig3-12.yaml
	$(AFMS) beam1d configs/fig3-13.yaml
	$(AFMS) beam1d configs/fig3-14.yaml
	$(AFMS) beam1d configs/table3-3-optimized.yaml
	$(AFMS) beam1d configs/fig3-15.yaml
	$(AFMS) beam1d configs/fig3-16.yaml
	$(AFMS) beam1d configs/fig3-17.yaml
	$(AFMS) beam1d configs/sec3-5-transient.yaml
	$(AFMS) beam1d configs/sec3-7-example.yaml
	$(AFMS) beam1d configs/sec3-7-sfb.yaml
	$(AFMS) beam1d configs/sec3-7-massless.yaml
	$(AFMS) beam1d configs/fig3-28.yaml
	$(AFMS) beam1d configs/fig3-29.yaml
	$(AFMS) beam1d configs/fig3-30-model.yaml
	$(AFMS) beam1d configs/fig3-31.yaml
	$(AFMS) beam1d configs/fig3-32.yaml
	$(AFMS) beam1d configs/fig3-33.yaml
	$(AFMS) sweep configs/fig3-18.yaml
	$(AFMS) sweep configs/fig3-19.yaml
	$(AFMS) sweep configs/fig3-20.yaml
	$(AFMS) sweep configs/fig3-21.yaml
	$(AFMS) sweep configs/fig3-22.yaml
	$(AFMS) sweep configs/fig3-23.yaml
	$(AFMS) sweep configs/fig3-24.yaml
	$(AFMS) sweep configs/fig3-25.yaml
	$(AFMS) sweep configs/fig3-26.yaml
	$(AFMS) sweep configs/fig3-27.yaml
	$(AFMS) sweep configs/table3-3-optimize.yaml

# Prints each Chapter 3 number of the thesis beside ours (the table kept in REPRODUCTION.md).
reproduce3: chapter3
	$(PYTHON) reproduction/chapter3.py
	$(PYTHON) reproduction/chapter3_sweeps.py

# Chapter 4: the bar-joint model's case files, the Fig 4-7 N study, the K fits against the FSI numbers
# of the text (configs/fsi/, afms fitk) and the Sec 4.8 manoeuvres and a navigation demo (afms steer).
chapter4:
	$(AFMS) bar2d configs/fig4-2.yaml
	$(AFMS) bar2d configs/fig4-3.yaml
	$(AFMS) bar2d configs/sec4-5.yaml
	$(AFMS) bar2d configs/tethered-heave.yaml
	$(AFMS) sweep configs/fig4-7.yaml
	$(AFMS) fitk configs/fsi/fig4-8.yaml
	$(AFMS) fitk configs/fsi/sec4-2.yaml
	$(AFMS) fitk configs/fsi/sec4-2-in-plane.yaml
	$(AFMS) fitk configs/fsi/fig4-12.yaml
	$(AFMS) fitk configs/fsi/table4-1.yaml
	$(AFMS) fitk configs/fsi/table5-1.yaml
	$(AFMS) steer configs/fig4-20.yaml
	$(AFMS) steer configs/fig4-22.yaml
	$(AFMS) steer configs/navigate-demo.yaml

# Prints each Chapter 4 number of the thesis beside ours (the table kept in REPRODUCTION.md).
reproduce4: chapter4
	$(PYTHON) reproduction/chapter4.py

# Chapter 5 and Sec 3.9: master curves from (synthetic) DMA sweeps, Kaynak et al.'s experiments against the 1D
# beam (Fig 3-30) and against the 1D beam, the bar-joint model and the FSI (Table 5-1), and L1's calibration.
chapter5:
	$(AFMS) compare-exp configs/materials/phrozen.yaml
	$(AFMS) compare-exp configs/materials/peg.yaml
	$(AFMS) compare-exp configs/fig3-30.yaml
	$(AFMS) compare-exp configs/table5-1.yaml
	$(AFMS) compare-exp configs/chapter5-L1.yaml

# Prints each Chapter 5 number of the thesis beside ours (the table kept in REPRODUCTION.md).
reproduce5: chapter5
	$(PYTHON) reproduction/chapter5.py

# afms's own 2D FSI (issue #16): the Sec 4.2 swimmers in 2D Stokes flow (1 and 2 minutes), the CRFT K that
# matches them (seconds) and Table 5-1's FSI column (9 minutes on one worker, about 5 on two)
fsi2d:
	$(AFMS) bar2d configs/fsi2d/sec4-2-uniform.yaml
	$(AFMS) bar2d configs/fsi2d/sec4-2-sperm.yaml
	$(AFMS) fitk configs/fsi2d/k-ours-in_plane.yaml
	$(AFMS) fitk configs/fsi2d/k-ours-out_of_plane.yaml
	$(AFMS) sweep configs/fsi2d/table5-1.yaml

# REPRODUCTION.md's issue #16 studies (box, walls, nu, E, W_z, spacing, bars, tolerance): about 30 minutes
fsi2d-studies:
	$(AFMS) bar2d configs/fsi2d/studies/resolution.yaml
	$(AFMS) bar2d configs/fsi2d/studies/domain.yaml
	$(AFMS) bar2d configs/fsi2d/studies/material.yaml
	$(AFMS) bar2d configs/fsi2d/studies/sperm.yaml
	$(AFMS) sweep configs/fsi2d/studies/bars.yaml

# REPRODUCTION.md's issue #18: Chapter 4's K studies with afms's own FSI (Figs 4-9 to 4-13, Sec 4.7), K against the
# 2D box (1x, 2x, 4x) and against the 3D model, and K on demand; about 100 FSI runs, about an hour on two workers
# (each FSI run is a bar2d run in runs/, so a stopped target resumes). `make reproduce-k` prints the tables.
fsi2d-k:
	$(AFMS) fitk configs/fsi2d/fig4-9.yaml
	$(AFMS) fitk configs/fsi2d/fig4-9-in_plane.yaml
	$(AFMS) fitk configs/fsi2d/fig4-10.yaml
	$(AFMS) fitk configs/fsi2d/fig4-11.yaml
	$(AFMS) fitk configs/fsi2d/fig4-12.yaml
	$(AFMS) fitk configs/fsi2d/fig4-13.yaml
	$(AFMS) fitk configs/fsi2d/sec4-7.yaml
	$(AFMS) fitk configs/fsi2d/k-claims.yaml
	$(AFMS) fitk configs/fsi2d/k-domain-1x.yaml
	$(AFMS) fitk configs/fsi2d/k-domain-2x.yaml
	$(AFMS) fitk configs/fsi2d/k-domain-4x.yaml
	$(AFMS) fitk configs/fsi2d/k-sbt3d.yaml
	$(AFMS) fitk configs/fsi2d/k-length-sbt3d.yaml
	$(AFMS) bar2d configs/fsi2d/k-on-demand.yaml

reproduce-k: fsi2d-k
	$(PYTHON) reproduction/k_studies.py

# REPRODUCTION.md's issue #17 (3D nonlocal slender-body hydrodynamics): the Sec 4.2 swimmers, their
# convergence, the CRFT K that matches them, Table 5-1 with every model, Fig 4-20 in 3D; about 20 minutes
sbt3d:
	$(AFMS) bar2d configs/sbt3d/sec4-2-uniform.yaml
	$(AFMS) bar2d configs/sbt3d/sec4-2-sperm.yaml
	$(AFMS) bar2d configs/sbt3d/studies/convergence.yaml
	$(AFMS) bar2d configs/sbt3d/studies/k-study.yaml
	$(AFMS) fitk configs/sbt3d/k-study-fit.yaml
	$(AFMS) fitk configs/sbt3d/k-study-fit-out_of_plane.yaml
	$(AFMS) compare-exp configs/sbt3d/table5-1.yaml
	$(AFMS) steer configs/sbt3d/fig4-20.yaml
	$(AFMS) steer configs/sbt3d/fig4-20-crft.yaml
	$(AFMS) bar2d configs/sbt3d/sec4-2-sperm-crft.yaml
	$(PYTHON) benchmarks/ribbons3d.py

bench:
	$(PYTHON) benchmarks/bench_beam1d_band.py
	$(PYTHON) benchmarks/bench_cli.py
	$(PYTHON) benchmarks/bench_sweep.py
	$(PYTHON) benchmarks/bench_bar2d.py
	$(PYTHON) benchmarks/bench_fitk.py
	$(PYTHON) benchmarks/bench_steer.py
	$(PYTHON) benchmarks/bench_compare_exp.py
	$(PYTHON) benchmarks/bench_bad_input.py
	$(PYTHON) benchmarks/bench_plot.py
	$(PYTHON) benchmarks/bench_stokes2d.py
	$(PYTHON) benchmarks/bench_sbt3d.py

clean-runs:
	rm -rf runs
