# Beyond one action: an ensemble of five dynamics models (gnn2d and four more seeds)
# planned with the members' mean and with mean - 1 x spread, and RoBE in a closed loop of up
# to three actions (robe_multi), with the default's main planner on training and combo; its
# main row is gnn2d. Lists replace the default's, so they are given whole. On top of the
# default configuration at config/full.yaml's sizes:
#   snakemake --cores 2 --configfile config/full.yaml experiments/beyond/beyond.yaml
# Findings: experiments/beyond/README.md.
models:
  gnn3d: {mode: 3d}  # config/full.yaml's, so that this overlay also runs on the default
  gnn2d_n100: {recipe: gnn2d, train_samples: 100}
  gnn2d_ens: {ensemble_of: gnn2d, members: 5}
evaluate:
  methods: [robe, robe_multi, geometric, ppo_sim, ppo_model]
  main_variant: gnn2d  # the cloth-only model the ensemble is made of
  variants: [gnn2d, gnn3d, gnn2d_n100, gnn2d_ens]
