"""Workflow glue: configuration, experiment tracking, tracked jobs and code hashes for the
Snakemake rules."""
