"""Evaluation and report: rollouts on the paper's distributions, records, Tables I and II,
paired differences and figures (paper Sec. IV)."""
