# Tiny override for CI: changes only sizes (sample counts, epochs, rollouts) of the default
# configuration, so the whole workflow runs end to end in a few minutes.
demo:
  seed: 0
