"""Baseline policies that RoBE is compared against (paper Sec. IV-B)."""
