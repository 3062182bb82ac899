# Beyond one action, on top of the default configuration at config/full.yaml's sizes: an ensemble of five dynamics
# models (gnn2d and four more seeds, one training job each) whose predicted F1 comes with a
# calibrated interval, planned with the members' mean and with mean - 1 x spread; and RoBE in
# a closed loop of up to three actions (robe_multi), both with the default's main planner, on
# the distributions and scenes the default evaluates its other model variants on (training
# and combo, 50 paired scenes each). Its main row is gnn2d, as measured, so gnn2d's rows are
# planned at the main row's sizes; the rest the default run made is kept:
#   snakemake --cores 2 --configfile config/full.yaml config/beyond.yaml
# (lists replace the default's, so they are given whole).
models:
  gnn3d: {mode: 3d}  # config/full.yaml's, so that this overlay also runs on the default
  gnn2d_n100: {mode: 2d, features: relative, train_samples: 100}
  gnn2d_ens: {ensemble_of: gnn2d, members: 5}
evaluate:
  methods: [robe, robe_multi, geometric, ppo_sim, ppo_model]
  main_variant: gnn2d  # the cloth-only model the ensemble is made of
  variants: [gnn2d, gnn3d, gnn2d_n100, gnn2d_ens]
