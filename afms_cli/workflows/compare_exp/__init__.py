"""afms compare-exp: materials (DMA/WLF) and experiments against the models (Chapter 5)."""
