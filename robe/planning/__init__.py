"""Planning: CMA-ES over the learned model, one entry point per method, input files
(paper Sec. III-D)."""
