# Named model recipes, each defined once. A model variant says `recipe: <name>` and adds or
# overrides keys of its own, e.g. `gnn2d_combo_bed_s1: {recipe: gnn2d_combo_bed, seed: 1}`.
# Always loaded with the configuration (robe.workflow.recipes, before the config is checked);
# the keys are those of `models.<variant>` in config/schema.yaml.
recipes:
  # The paper's cloth-only 2D model, nodes seen from the grasp: the default's gnn2d.
  gnn2d: {mode: 2d, features: relative}
  # gnn2d whose nodes also see their signed distance to the mattress's edges: the main model.
  gnn2d_bed: {mode: 2d, features: relative, bed: true}
  # gnn2d_bed trained on the combo distribution's draws: 10 combo shards numbered after its
  # held-out one, so none of its scenes is held out or evaluated.
  gnn2d_combo_bed: {mode: 2d, features: relative, bed: true, shards_of: {combo: 10}}
