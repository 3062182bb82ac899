# config/bed_ensemble.yaml's ensemble confirmed (docs/model.md, "More data, and three
# trainings at once"). Run on top of the default configuration and config/bed.yaml:
#   snakemake results/tables/differences.md --cores 2 --configfile config/config.yaml \
#     config/bed.yaml config/bed_ensemble.yaml config/bed_ensemble_confirm.yaml
# gnn2d_combo_bed_ens, planned with its members' mean, is the main row on 50 paired scenes of
# every distribution against geometric (its risk-averse planner is left out: it did worse on
# combo at 30 scenes).
evaluate:
  main_variant: gnn2d_combo_bed_ens
  variants: [gnn2d_combo_bed_ens]
  risks: []
  distributions: [training, body, pose, blanket, combo]
  rollouts_per_shard: {training: 50, body: 50, pose: 50, blanket: 50, combo: 50}
