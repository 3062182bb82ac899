$schema: "https://json-schema.org/draft/2020-12/schema"
description: RoBE workflow configuration
type: object
additionalProperties: false
properties:
  seed:
    description: Base seed; every random draw of the workflow derives from it.
    type: integer
    minimum: 0
    default: 0
  sim:
    description: >-
      Overrides of robe.sim.SimSettings fields (timestep, cloth_nx, ...); an empty
      mapping keeps the tuned defaults. Unknown names are rejected by the simulator.
    type: object
    default: {}
    additionalProperties:
      type: [number, integer, boolean]
  demo:
    description: One rollout simulated and drawn by the demo rule.
    type: object
    additionalProperties: false
    default: {}
    properties:
      distribution:
        description: Scene distribution of the demo rollout.
        type: string
        enum: [training, body, pose, blanket, combo]
        default: training
      seed:
        description: Scene seed of the demo rollout.
        type: integer
        minimum: 0
        default: 0
      action:
        description: Grasp x, grasp y, release x, release y in metres (bed frame).
        type: array
        items: {type: number}
        minItems: 4
        maxItems: 4
        default: [0.0, 0.95, 0.0, 0.05]
  data:
    description: Random-interaction data collection (one Snakemake job per shard).
    type: object
    additionalProperties: false
    default: {}
    properties:
      shards:
        description: Number of shards to collect per distribution (0 = none).
        type: object
        additionalProperties: false
        default: {training: 24, body: 1, pose: 1, blanket: 1, combo: 1}
        properties:
          training: {type: integer, minimum: 1, default: 24, description: Shards of the training distribution (the model's data).}
          body: {type: integer, minimum: 0, default: 1, description: Held-out shards of the body distribution.}
          pose: {type: integer, minimum: 0, default: 1, description: Held-out shards of the pose distribution.}
          blanket: {type: integer, minimum: 0, default: 1, description: Held-out shards of the blanket distribution.}
          combo: {type: integer, minimum: 0, default: 1, description: Held-out shards of the combo distribution.}
      samples_per_shard:
        description: Pick-and-place samples in each shard.
        type: integer
        minimum: 1
        default: 50
      actions_per_scene:
        description: >-
          Actions executed on each settled scene (exact re-use by forking the settled
          world; 1 = a fresh scene per sample, as the paper).
        type: integer
        minimum: 1
        default: 1
      max_retries:
        description: Grasp re-draws allowed per action before a scene is skipped.
        type: integer
        minimum: 1
        default: 200
      split:
        description: Deterministic split of each distribution's samples.
        type: object
        additionalProperties: false
        default: {}
        properties:
          seed: {type: integer, minimum: 0, default: 0, description: Seed of the split permutation.}
          val_fraction: {type: number, minimum: 0, maximum: 0.5, default: 0.1, description: Fraction of samples for validation.}
          test_fraction: {type: number, minimum: 0, maximum: 0.5, default: 0.1, description: Fraction of samples for test.}
  graph:
    description: Point cloud to graph processing (SPEC section 3).
    type: object
    additionalProperties: false
    default: {}
    properties:
      voxel: {type: number, exclusiveMinimum: 0, default: 0.05, description: Voxel grid size in metres.}
      radius: {type: number, exclusiveMinimum: 0, default: 0.06, description: Edge radius d in metres.}
