# Does the room a perfect model would find survive a robot's execution error?
# (docs/planning.md, "The ceiling under execution noise".) On top of the default run's outputs
# (its models, scenes and geometric rows; nothing is collected or trained):
#
#   snakemake --cores 2 results/tables/readings.md --configfile config/config.yaml config/ceiling_noise.yaml
#
# The main planner's ceiling (CMA-ES over the simulator itself, 6 iterations x 8 = 48
# simulated candidates from the rule's action) on the first 20 main-row scenes of training
# and combo (each target twice); its chosen action and the rule's action are then executed
# again at 4 Gaussian offsets of 1 cm and of 2 cm per coordinate, the same offsets for both.
evaluate:
  methods: [robe, geometric, ceiling]
  main_variant: gnn2d  # the model its planned column was measured with
  ceiling:
    readings: [fscore-warm]
    distributions: [training, combo]
    shards: 1
    noise: [0.01, 0.02]
    noise_samples: 4
  row_rollouts: {ceiling: 20}
