"""Geometry and scoring: the bed, the person's body points and targets, coverage, the
objective O and the F-score (paper Sec. III-C, IV-A)."""
