# bed_ensemble.yaml's ensemble, planned with its members' mean, as the main row on 50 paired
# scenes of every distribution against geometric. On top of the default configuration,
# bed.yaml and bed_ensemble.yaml:
#   snakemake results/tables/differences.md --cores 2 --configfile config/config.yaml \
#     experiments/bed/bed.yaml experiments/bed_more/bed_ensemble.yaml experiments/bed_more/bed_ensemble_confirm.yaml
# Findings: experiments/bed_more/README.md.
evaluate:
  main_variant: gnn2d_combo_bed_ens
  variants: [gnn2d_combo_bed_ens]
  risks: []
  distributions: [training, body, pose, blanket, combo]
  rollouts_per_shard: {training: 50, body: 50, pose: 50, blanket: 50, combo: 50}
