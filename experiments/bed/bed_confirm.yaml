# bed.yaml's combo model confirmed as the main row on 50 paired scenes of every distribution,
# beside two checks on the first 30 scenes of training and combo: the same recipe with another
# seed (gnn2d_combo_bed_s1), and half training, half combo draws (gnn2d_mix_bed). On top of
# the default configuration and bed.yaml:
#   snakemake results/tables/differences.md --cores 2 \
#     --configfile config/config.yaml experiments/bed/bed.yaml experiments/bed/bed_confirm.yaml
# Findings: experiments/bed/README.md.
models:
  gnn2d_combo_bed_s1: {recipe: gnn2d_combo_bed, seed: 1}
  gnn2d_mix_bed: {recipe: gnn2d_bed, shards_of: {training: 5, combo: 5}}
evaluate:
  main_variant: gnn2d_combo_bed
  variants: [gnn2d_combo_bed, gnn2d_combo_bed_s1, gnn2d_mix_bed]
  distributions: [training, body, pose, blanket, combo]
  rollouts_per_shard: {training: 50, body: 50, pose: 50, blanket: 50, combo: 50}
