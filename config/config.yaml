# Default configuration: sized for a workstation without a GPU.
# Every key is documented in config/schema.yaml; config/paper.yaml holds paper scale.

# Base seed: every random draw of the workflow derives from it.
seed: 0

# Overrides of the simulator's settings (robe.sim.SimSettings); empty = tuned defaults.
sim: {}

# One simulated rollout with a picture, to see the simulator at work.
demo:
  distribution: training
  seed: 0
  action: [0.0, 0.95, 0.0, 0.05]
