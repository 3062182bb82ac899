"""RoBE: Robust Body Exposure, rebuilt.

Plan a single blanket pick-and-place that uncovers one named body part of a person
in bed, by CMA-ES over a graph-neural-network model of cloth dynamics learned in
PyBullet simulation.
"""

__version__ = "0.1.0"
