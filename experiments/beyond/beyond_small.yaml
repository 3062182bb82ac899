# The beyond-one-action comparison at laptop size, on top of beyond.yaml: 400 training
# samples, the RoBE rows only (single-step gnn2d, the ensemble both ways, the closed loop),
# the reference objective, and 20 paired scenes per distribution:
#   snakemake results/tables/table1.md results/models/gnn2d_ens/model.pt --cores 2 \
#     --configfile config/full.yaml experiments/beyond/beyond.yaml experiments/beyond/beyond_small.yaml
# Findings: experiments/beyond/README.md.
data:
  shards: {training: 8}
evaluate:
  methods: [robe, robe_multi]
  variants: [gnn2d, gnn2d_ens]
  variant_distributions: [training, body, pose, blanket, combo]
  readings: [reference]
  shards: 2
  variant_shards: 2
