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
