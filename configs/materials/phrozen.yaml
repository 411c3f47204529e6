title: "Phrozen resin: WLF master curves from (synthetic) DMA sweeps, IET-anchored (Sec 5.2, 5.4, Figs 5-8, 5-9)"
# The DMA table is SYNTHETIC (synthetic_dma.py: the thesis's C1 = 40, C2 = 290 with an assumed curve shape;
# the measured curves are only in Figs 5-8/5-9). The fit must give back C1, C2 within its uncertainty.
# The run writes master.yaml; configs/materials/phrozen.master.yaml is that file, kept for the case files.
dma:
  table: phrozen-synthetic-dma.csv
  name: phrozen (synthetic DMA)
  reference_temperature: 25 C
  degree: 7                        # the lowest degree at which the collapse residual reaches the noise (REPRODUCTION.md)
  fit_on: [storage, loss]
  iet: {modulus: 100 MPa}          # Sec 5.4, "equivalent to the lowest frequency"
  evaluate_at: [100 Hz, 500 Hz]    # the L1/L2 actuation frequencies (Sec 5.5)
