"""Data and graphs: random-interaction collection, blanket clouds, radius graphs, datasets
(paper Sec. III-A, III-B)."""
