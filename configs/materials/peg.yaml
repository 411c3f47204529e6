title: "PEG resin: WLF master curves from (synthetic) DMA sweeps, IET-anchored (Sec 5.4, Figs 5-10, 5-11)"
# SYNTHETIC DMA (synthetic_dma.py, from the thesis's C1 = 10, C2 = 60); the measured curves are only in figures.
# The thesis notes the PEG loss factor does not collapse (TTS fails for it): fit the storage modulus only.
dma:
  table: peg-synthetic-dma.csv
  name: PEG (synthetic DMA)
  reference_temperature: 25 C
  degree: 7                        # the lowest degree at which the collapse residual reaches the noise (REPRODUCTION.md)
  fit_on: [storage]
  iet: {modulus: 20 MPa}
  evaluate_at: [4600 Hz]           # Kaynak et al.'s actuation frequency (Sec 3.9)
