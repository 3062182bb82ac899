# Does the room a perfect model would find survive a robot's execution error? The main
# planner's ceiling (CMA-ES over the simulator, 6 iterations x 8) on the first 20 main-row
# scenes of training and combo; its chosen action and the rule's are executed again at 4
# Gaussian offsets of 1 cm and of 2 cm per coordinate. On top of the default run's outputs:
#   snakemake --cores 2 results/tables/readings.md --configfile config/config.yaml experiments/ceiling_noise/ceiling_noise.yaml
# Findings: experiments/ceiling_noise/README.md.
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
