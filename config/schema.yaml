$schema: "https://json-schema.org/draft/2020-12/schema"
# config/config.yaml is loaded before every overlay and holds the value of each key it sets; a
# default here is only for a key it leaves out.
description: RoBE workflow configuration
type: object
additionalProperties: false
properties:
  seed:
    description: Base seed; every random draw of the workflow derives from it.
    type: integer
    minimum: 0
  cost:
    description: "What a run of this configuration costs, as measured (wall time, machine, core-hours); informational, `robe config` prints it with every setting."
    type: string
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
        x-robe-names: distributions
      seed:
        description: Scene seed of the demo rollout.
        type: integer
        minimum: 0
      action:
        description: Grasp x, grasp y, release x, release y in metres (bed frame).
        type: array
        items: {type: number}
        minItems: 4
        maxItems: 4
  data:
    description: Random-interaction data collection (one Snakemake job per shard).
    type: object
    additionalProperties: false
    default: {}
    properties:
      shards:
        description: >-
          Shards to collect per distribution (0 or absent = none). The training
          distribution's shards are the model's data (at least one); the others are held
          out to measure how the model generalises.
        type: object
        propertyNames: {x-robe-names: distributions}
        additionalProperties: {type: integer, minimum: 0}
      samples_per_shard:
        description: Pick-and-place samples in each shard.
        type: integer
        minimum: 1
      actions_per_scene:
        description: >-
          Actions executed on each settled scene (exact re-use by forking the settled
          world; 1 = a fresh scene per sample, as the paper).
        type: integer
        minimum: 1
      max_retries:
        description: Grasp re-draws allowed per action before a scene is skipped.
        type: integer
        minimum: 1
      split:
        description: Deterministic split of each distribution's samples.
        type: object
        additionalProperties: false
        default: {}
        properties:
          seed: {type: integer, minimum: 0, description: Seed of the split permutation.}
          val_fraction: {type: number, minimum: 0, maximum: 0.5, description: Fraction of samples for validation.}
          test_fraction: {type: number, minimum: 0, maximum: 0.5, description: Fraction of samples for test.}
  graph:
    description: Point cloud to graph processing (paper Sec. III-B).
    type: object
    additionalProperties: false
    default: {}
    properties:
      voxel: {type: number, exclusiveMinimum: 0, description: Voxel grid size in metres.}
      radius: {type: number, exclusiveMinimum: 0, description: Edge radius d in metres.}
  mlflow:
    description: MLflow store of the workflow's runs (relative paths are relative to the workdir).
    type: object
    additionalProperties: false
    default: {}
    properties:
      uri: {type: string, description: "Tracking URI: a SQLite file (sqlite:///relative or sqlite:////absolute) or an http(s) tracking server."}
      artifact_root: {type: string, description: Artifact root of the experiment (a path or a URI).}
      experiment: {type: string, description: Experiment name.}
  train:
    description: Training settings shared by every model variant (robe.model.settings.TrainConfig; defaults from it).
    type: object
    additionalProperties: false
    default: {}
    properties:
      epochs: {type: integer, minimum: 1, description: Training epochs (paper 250).}
      batch_size: {type: integer, minimum: 1, description: Graphs per batch (paper 100).}
      lr: {type: number, exclusiveMinimum: 0, description: Adam learning rate (paper 1e-4).}
      seed: {type: integer, minimum: 0, description: Seed of initialisation and batch order.}
      device: {type: string, x-robe-names: devices, description: "Where to train; auto = cuda if available."}
      threads: {type: integer, minimum: 1, description: CPU threads (and Snakemake threads) of a training job.}
      coverage_weight: {type: number, minimum: 0, description: "Weight of a loss on the body points' coverage after the pull (soft coverage under the predicted nodes against the simulated coverage, robe.model.coverage) beside the displacement loss; 0 = the paper's loss alone."}
      pair_weight: {type: number, minimum: 0, description: "Weight of a loss on the change in the body points' coverage between two pulls of one settled scene (the squared difference of their coverage errors, robe.model.coverage); training batches then hold whole scenes; 0 = off."}
      select: {type: string, x-robe-names: selections, description: "Which epoch's weights a training keeps: the lowest validation loss (the paper's), or the lowest F1 error on the validation split (mean |predicted - simulated| F1 over every target, what the planner ranks actions by; both are logged every epoch)."}
  recipes:
    description: "Named model recipes added to config/recipes.yaml's (a name here wins): name -> the keys of a model variant, which a variant takes with recipe: <name>."
    type: object
    propertyNames: {pattern: "^[A-Za-z0-9_]+$"}
    additionalProperties: {type: object}
  models:
    description: Model variants, by name (the name becomes a wildcard and a run name).
    type: object
    minProperties: 1
    propertyNames: {pattern: "^[A-Za-z0-9_]+$"}
    additionalProperties:
      type: object
      additionalProperties: false
      properties:
        mode: {type: string, enum: [2d, 3d], default: 2d, description: 2D graphs (the paper's main model) or 3D.}
        observation: {type: string, enum: [surface, vertices], default: surface, description: "What the model observes of the blanket: its surface points (as a depth camera) or the simulator's mesh vertices (the reference's way)."}
        recipe: {type: string, pattern: "^[A-Za-z0-9_]+$", description: "A named recipe (config/recipes.yaml, or this config's recipes section) whose keys the variant takes before its own; expanded before the config is checked."}
        file: {type: string, description: "A model file (robe plan's format; a relative path is relative to the repository) to evaluate instead of training one: copied in and logged as its own run, with the metrics.json beside it if there is one."}
        heldout: {type: boolean, description: "With file: also measure the model on this run's held-out distributions, as a trained variant is."}
        ensemble_of: {type: string, pattern: "^[A-Za-z0-9_]+$", description: "An ensemble variant: the base variant whose settings its members share (the base, then the base with seeds train.seed + 1, ...); no other keys."}
        members: {type: integer, minimum: 1, maximum: 20, description: "An ensemble's number of members K (one training job each)."}
        search_with: {type: string, pattern: "^[A-Za-z0-9_]+$", description: "A search-and-choose variant (robe.model.pair): CMA-ES searches with this trained variant, and choose_with picks the action among its best distinct candidates and the rule's; no training of its own, no other keys but the choose_ ones."}
        choose_with: {type: string, pattern: "^[A-Za-z0-9_]+$", description: "With search_with: the trained variant that rates the candidates and reports the plan's prediction (one trained on other data errs elsewhere, so the search's optimism does not carry over)."}
        choose_among: {type: integer, minimum: 1, description: "With search_with: how many of the search's best distinct candidates the chooser rates (the rule's action besides, with the warm start); 8 if not given."}
        choose_weight: {type: number, minimum: 0, maximum: 1, description: "With search_with: the chooser's share of the score that picks (1: the chooser alone; 0.5: the two models' mean); 1 if not given."}
        features: {type: string, enum: [absolute, relative], default: absolute, description: "Node inputs: positions in the bed frame (the paper's) or seen from the grasp (robe.model.features)."}
        body: {type: boolean, default: false, description: "Whether every node also sees the person under the blanket: the vector to the nearest body point and its length, clipped at 0.3 m (robe.geometry.body.body_features). The paper's model sees the cloth alone."}
        bed: {type: boolean, default: false, description: "Whether every node also sees the mattress's edges: its signed distance to each of the four, clipped at 0.3 m (robe.geometry.bed.bed_features). A grasp-relative model otherwise cannot tell where a shifted blanket drops over an edge."}
        train_samples: {type: [integer, "null"], minimum: 1, default: null, description: Training graphs used (a prefix of the training split; null = all).}
        extra_shards: {type: integer, minimum: 1, description: "Train on the random training shards and this many more (numbered after them; a dataset of its own, results/data/rounds/<variant>/), e.g. a larger random dataset beside the default's."}
        shards_of:
          type: object
          propertyNames: {enum: [training, body, pose, blanket, combo]}
          additionalProperties: {type: integer, minimum: 0}
          description: "Train on random data of these distributions instead of the training data, this many shards each (numbered after data.shards', so fresh scenes outside every held-out set; a dataset of its own, results/data/rounds/<variant>/): blanket placements, bodies and poses varied in the data. The paper trains on the training distribution only."
        near_rule: {type: number, exclusiveMinimum: 0, maximum: 1, description: "With shards_of: draw this share of the pulls near the geometric rule's action for a target drawn at random (a Gaussian of near_sigma around it in the normalised action space, where the warm-started planner searches) and the rest uniformly; the variant collects shards of its own on the same scene-seed stream as the random shards of those numbers. The paper's data is uniform."}
        near_sigma: {type: number, exclusiveMinimum: 0, description: "With near_rule: the Gaussian's standard deviation in the normalised [-1, 1]^4 action space (default plan.sigma0, the planner's initial step, which is the same scale with the sim action space and no trust region)."}
        data_of: {type: string, description: "Train on the dataset of this aggregation round's variant or of a variant with extra_shards (for example a round's data at another number of epochs)."}
        coverage_of: {type: string, pattern: "^[A-Za-z0-9_]+$", description: "A coverage-model variant (robe.model.point_coverage): a head that predicts each body point's probability of being covered, trained with binary cross-entropy on the simulated coverage, on the predictions of this trunk (a trained or imported 2D variant, frozen); the planner scores the F-score of expected counts. Takes hidden, neighbours, coverage_shards and the head's epochs, batch_size, lr, seed, weight_decay, rank_weight, conservative, finds, finds_sigma and place; no other keys."}
        coverage_shards:
          type: [integer, object]
          minimum: 1
          propertyNames: {enum: [training, body, pose, blanket, combo]}
          additionalProperties: {type: integer, minimum: 0}
          description: "With coverage_of: the head learns from random shards of its own (results/data/coverage/<variant>/) instead of the trunk's training data: a number of training shards, or a number per distribution (a mixture, for example {combo: 4}), numbered after the configured ones (the training distribution's after the trunk's), so samples the trunk never saw."
        neighbours: {type: integer, minimum: 1, description: "With coverage_of: the predicted nodes nearest each body point that the head reads (default 8)."}
        weight_decay: {type: number, minimum: 0, description: "With coverage_of: the head's Adam weight decay (default 0)."}
        place: {type: boolean, description: "With coverage_of: whether the head sees each body point's position on the bed (default true); without it, only offsets from the predicted nodes, the grasp and the release."}
        rank_weight: {type: number, minimum: 0, description: "With coverage_of: weight of a ranking loss beside the cross-entropy: for every target and every two pulls of one settled scene whose simulated F1 differ by more than 0.02, a logistic loss on their expected F1's difference in the simulator's order (batches then hold whole scenes; default 0)."}
        conservative: {type: number, minimum: 0, description: "With coverage_of: weight of a conservative penalty beside the cross-entropy (after Conservative Objective Models): per settled scene and target, the head's expected F1 of the candidate it would pick among finds actions drawn around the geometric rule's, minus its expected F1 of the scene's own pulls; batches then hold whole scenes (default 0)."}
        finds: {type: integer, minimum: 1, description: "With conservative: candidate actions per target and settled scene (default 4)."}
        finds_sigma: {type: number, exclusiveMinimum: 0, description: "With conservative: the candidates' Gaussian around the geometric rule's action, normalised action space (default 0.2, plan.sigma0)."}
        radius: {type: number, exclusiveMinimum: 0, description: "Edge radius (m) of this variant's graphs, overriding graph.radius: at the default 5 cm voxels, 0.06 joins a node to its 4 nearest neighbours, 0.075 to 8 (the diagonals too). The voxel size is the workflow's for every variant, since the F-score's cover radius is tied to it."}
        hidden: {type: integer, minimum: 4, description: Latent width (default the model's).}
        steps: {type: integer, minimum: 1, description: Message-passing steps (default 4).}
        epochs: {type: integer, minimum: 1, description: Overrides train.epochs.}
        batch_size: {type: integer, minimum: 1, description: Overrides train.batch_size.}
        lr: {type: number, exclusiveMinimum: 0, description: Overrides train.lr.}
        seed: {type: integer, minimum: 0, description: Overrides train.seed.}
        coverage_weight: {type: number, minimum: 0, description: Overrides train.coverage_weight.}
        pair_weight: {type: number, minimum: 0, description: Overrides train.pair_weight.}
        select: {type: string, x-robe-names: selections, description: Overrides train.select.}
  ppo:
    description: PPO baseline training, one policy per target (robe.baselines.ppo.config.PPOConfig; defaults from it).
    type: object
    additionalProperties: false
    default: {}
    properties:
      timesteps: {type: integer, minimum: 1, description: "Environment steps per policy (paper: 1,000,000); each is one simulated pick-and-place."}
      n_steps: {type: integer, minimum: 1, description: Rollout length per update.}
      batch_size: {type: integer, minimum: 1, description: Minibatch size (must divide n_steps).}
      n_epochs: {type: integer, minimum: 1, description: Optimisation epochs per update.}
      learning_rate: {type: number, exclusiveMinimum: 0, description: Adam learning rate.}
      net_arch: {type: array, items: {type: integer, minimum: 1}, description: "Hidden layers of policy and value networks (paper: [100, 100])."}
      pool_size: {type: integer, minimum: 1, description: Pre-settled scenes per policy, re-used exactly by forking.}
  ppo_model:
    description: PPO on the learned dynamics model, one policy per target (robe.baselines.ppo.model_env; PPOConfig's keys, defaults from it, plus the model).
    type: object
    additionalProperties: false
    default: {}
    properties:
      timesteps: {type: integer, minimum: 1, description: "Environment steps per policy; each is one model prediction."}
      n_steps: {type: integer, minimum: 1, description: Rollout length per update.}
      batch_size: {type: integer, minimum: 1, description: Minibatch size (must divide n_steps).}
      n_epochs: {type: integer, minimum: 1, description: Optimisation epochs per update.}
      learning_rate: {type: number, exclusiveMinimum: 0, description: Adam learning rate.}
      net_arch: {type: array, items: {type: integer, minimum: 1}, description: "Hidden layers of policy and value networks (paper: [100, 100])."}
      pool_size: {type: integer, minimum: 1, description: Settled training scenes (from the collected data) whose predicted outcomes the policy learns on.}
      model: {type: string, pattern: "^[A-Za-z0-9_]+$", description: The trained 2D model variant (a key of models) the environment predicts with.}
  plan:
    description: "CMA-ES planner settings (robe.planning.settings.PlanConfig; defaults from it). reading, start, margin, trust, jitter, grasp and risk are set by each planner's name (evaluate.readings, aggregation.planner) and must stay at their defaults here."
    type: object
    additionalProperties: false
    default: {}
    properties:
      iterations: {type: integer, minimum: 1, description: CMA-ES iterations.}
      population: {type: integer, minimum: 2, description: CMA-ES population size.}
      sigma0: {type: number, exclusiveMinimum: 0, description: "Initial step size in the normalised [-1, 1]^4 space."}
      stop_at: {type: number, description: Stop once the best objective reaches this.}
      reading: {type: string, x-robe-names: readings, description: Reading of the objective (robe.geometry.objective).}
      start: {type: string, enum: [reference, geometric], description: "Where CMA-ES starts: the reference's mean per target region, or the geometric baseline's action (scored first)."}
      margin: {type: number, minimum: 0, description: "With start geometric: keep the rule's action unless the best candidate's objective beats it by this much."}
      trust: {type: number, minimum: 0, description: "With start geometric: search only actions within this distance (m, per coordinate) of the rule's action (0: the whole action space)."}
      jitter: {type: number, minimum: 0, description: "Score each candidate as the mean objective over itself and jitter_samples - 1 copies moved by Gaussian offsets of this standard deviation (m), the same offsets for every candidate of a plan (0: the candidate alone)."}
      jitter_samples: {type: integer, minimum: 1, description: "How many actions a jittered candidate's score averages, itself included."}
      grasp: {type: string, enum: [any, cloth], description: "Grasps CMA-ES tries: anywhere in the action space (the reference's), or moved to the nearest observed cloth point (every candidate holds cloth)."}
      risk: {type: number, minimum: 0, description: "With an ensemble model: score candidates by the members' mean objective minus risk times their spread."}
  aggregation:
    description: "On-policy data aggregation (robe.data.aggregate): round r plans with the round r-1 model (round 0: base) on fresh scenes of aggregation.distribution, executes the plan and the search's next-best candidates, adds them to the data and trains <base>_r<r> on everything so far (a model variant with the base's settings)."
    type: object
    additionalProperties: false
    default: {}
    properties:
      rounds: {type: integer, minimum: 0, default: 0, description: "Rounds R (0: no aggregation); adds the variants <base>_r1 .. <base>_rR."}
      base: {type: string, pattern: "^[A-Za-z0-9_]+$", default: gnn2d, description: "The trained variant of round 0; every round trains on its dataset (the random training data, or its shards_of or extra_shards) and the rounds so far."}
      distribution: {type: string, enum: [training, body, pose, blanket, combo], default: training, description: "The distribution of the rounds' fresh scenes (the paper's protocol: training; combo, where plans are over-rated most)."}
      planner: {type: [string, "null"], x-robe-pattern: planners, default: null, description: "The planner that collects (null: evaluate.readings[0], the main planner)."}
      shards: {type: integer, minimum: 1, default: 4, description: Collection jobs per round.}
      scenes_per_shard: {type: integer, minimum: 1, default: 10, description: Fresh scenes per job.}
      actions_per_scene: {type: integer, minimum: 1, default: 4, description: "Actions executed per scene: the plan, then the search's next-best distinct candidates (exploration)."}
      control_shards: {type: integer, minimum: 0, default: 0, description: "More random shards for the equal-budget control <base>_random (trained on the base's data and these: training shards, or with a shards_of base more shards of aggregation.distribution; 0: no control). Size them to the rounds' samples."}
  ranking:
    description: "The ranking measurement (robe.evaluation.ranking; rules/ranking.smk): on settled scenes of their own, whether each model orders actions as the simulator does (results/tables/ranking.md, and metrics ranking.<distribution>.* of each model's training run). Planned with the main planner (evaluate.readings[0])."
    type: object
    additionalProperties: false
    default: {}
    properties:
      variants: {type: array, items: {type: string}, default: [], description: "Model variants to rank (keys of models); none by default, when the measurement is not run."}
      distributions: {type: array, items: {type: string, enum: [training, body, pose, blanket, combo]}, default: [training, combo], description: Distributions measured.}
      scenes: {type: integer, minimum: 1, default: 20, description: "Settled scenes per distribution (targets cycle through the ten)."}
      radii: {type: array, items: {type: number, exclusiveMinimum: 0}, default: [0.05, 0.10, 0.20], description: "Moves of the rule's action in the fixed set (m, in the 4-D action space)."}
      directions: {type: integer, minimum: 0, default: 2, description: Uniform directions per move length.}
      random: {type: integer, minimum: 0, default: 4, description: Uniform random actions with cloth under the grasp per scene.}
      candidates: {type: integer, minimum: 1, default: 3, description: "Each model's own actions per scene: its plan and the search's next-best distinct candidates."}
  multistep:
    description: RoBE in a closed loop (method robe_multi; robe.planning.multistep.uncover).
    type: object
    additionalProperties: false
    default: {}
    properties:
      max_steps: {type: integer, minimum: 1, maximum: 3, default: 3, description: The most actions of one episode.}
      min_gain: {type: number, minimum: 0, default: 0.02, description: "Stop once the best next action's predicted F1 gains less than this."}
  evaluate:
    description: The evaluation grid (robe.workflow.grid, robe.evaluation.rollouts).
    type: object
    additionalProperties: false
    default: {}
    properties:
      methods:
        description: "Methods to evaluate: robe, robe_multi (RoBE with up to three actions, on the main variant), geometric, ppo_sim (PPO trained in the simulator), ppo_model (PPO trained on the learned model)."
        type: array
        items: {type: string, x-robe-names: eval_methods}
      variants:
        description: RoBE model variants to evaluate (names from `models`).
        type: array
        items: {type: string, pattern: "^[A-Za-z0-9_]+$"}
      main_variant: {type: string, description: The variant reported as "RoBE" in the tables.}
      readings:
        description: "RoBE's planners, evaluated on the main variant without retraining. Each is a planner's name (robe.planning.spec, whose PATTERN is the names' pattern here; `robe plan --help` lists the parts): an objective reading with optional parts, for example fscore-warm-margin10. The first is the main planner: the main RoBE row's, and the only one for the other variants."
        type: array
        minItems: 1
        items: &planner {type: string, x-robe-pattern: planners}
      variant_readings:
        description: "Planners of a variant other than the main one, by variant (default: the first of readings), e.g. the paper's recipe {gnn2d: [reference]} beside an aggregated main variant."
        type: object
        default: {}
        additionalProperties: {type: array, minItems: 1, items: *planner}
      ceiling:
        description: "Upper bound per planner (method ceiling, robe.evaluation.ceiling): CMA-ES with every candidate simulated instead of predicted, what a perfect model would give. On the first shards of the main rows' scenes."
        type: object
        additionalProperties: false
        default: {}
        properties:
          readings: {type: array, items: *planner, default: [reference, paper, fscore], description: Planners whose ceiling is measured (one job group each).}
          distributions: {type: array, items: {type: string, x-robe-names: distributions}, default: [training, combo], description: Distributions measured.}
          shards: {type: integer, minimum: 1, default: 2, description: Shards per cell (at most evaluate.shards).}
          iterations: {type: integer, minimum: 1, default: 6, description: CMA-ES iterations (each population simulated).}
          population: {type: integer, minimum: 2, default: 8, description: CMA-ES population.}
          noise:
            description: "Execution noise (m, Gaussian per action coordinate): for each level the ceiling's chosen action and the geometric rule's action are simulated again at noise_samples offsets shared by both (columns f1_noise<mm>mm, rule_f1_noise<mm>mm). Empty: off."
            type: array
            items: {type: number, minimum: 0.001, maximum: 0.2}
            uniqueItems: true
            default: []
          noise_samples: {type: integer, minimum: 1, default: 4, description: Offsets per noise level.}
      headroom:
        description: "Upper bound of the main variant's own search (method headroom): its best distinct candidates by predicted objective, each simulated; the F1 a perfect ranking of them reaches."
        type: object
        additionalProperties: false
        default: {}
        properties:
          readings: {type: array, items: *planner, default: [reference], description: Planners of the main variant measured.}
          distributions: {type: array, items: {type: string, x-robe-names: distributions}, default: [training, blanket, combo], description: Distributions measured.}
          shards: {type: integer, minimum: 1, default: 5, description: Shards per cell (at most evaluate.shards).}
          candidates: {type: integer, minimum: 1, default: 8, description: Candidates simulated per plan.}
      risks:
        description: "Ensemble variants are also evaluated with the planner scoring the members' mean objective minus k times their spread, for each k > 0 listed."
        type: array
        items: {type: number, minimum: 0}
        default: [1.0]
      distributions:
        description: Distributions of the grid.
        type: array
        items: {type: string, x-robe-names: distributions}
      shards: {type: integer, minimum: 1, description: Shards (jobs) per cell of the main rows.}
      variant_shards: {type: integer, minimum: 1, description: Shards per cell of the other RoBE variants (at most shards).}
      variant_distributions:
        description: "Distributions of the other RoBE rows (the other variants and the closed loop), of those in the grid: the model ablation needs no five-distribution grid to rank variants."
        type: array
        items: {type: string, x-robe-names: distributions}
      rollouts_per_shard:
        description: "Rollouts per shard, one number or one per distribution of the grid (a job's size: each job pays its process start once); rollout k has target k mod 10, so a multiple of 10 gives every target equally often (paper: 500 per cell, random targets)."
        oneOf:
          - {type: integer, minimum: 1}
          - type: object
            propertyNames: {x-robe-names: distributions}
            additionalProperties: {type: integer, minimum: 1}
      row_rollouts:
        description: "Rows that decide with fewer paired scenes than the main rows: each evaluates only the first N rollouts of every shard it runs on (null or absent: all). readings: the main variant's readings after the first; variants: the other RoBE rows (other variants, the closed loop); ppo_sim, ppo_model: the PPO rows; ceiling, headroom: the upper bounds."
        type: object
        additionalProperties: false
        default: {}
        properties:
          readings: {type: [integer, "null"], minimum: 1}
          variants: {type: [integer, "null"], minimum: 1}
          ppo_sim: {type: [integer, "null"], minimum: 1}
          ppo_model: {type: [integer, "null"], minimum: 1}
          ceiling: {type: [integer, "null"], minimum: 1}
          headroom: {type: [integer, "null"], minimum: 1}
      action_space: {type: string, enum: [sim, robot], description: Action space of every method.}
      protocol:
        description: "The comparison protocol (robe.evaluation.protocol; results/tables/protocol.md): recipes, each a list of model variants (its trainings, for example one per seed) planned with the main planner on the grid's scenes; per scene a recipe's F1 is its variants' mean, compared paired by scene with geometric and with the reference recipe. Empty: no protocol table."
        type: object
        additionalProperties: false
        default: {}
        properties:
          recipes:
            type: object
            propertyNames: {pattern: "^[A-Za-z0-9_]+$"}
            additionalProperties: {type: array, minItems: 1, items: {type: string}}
          reference: {type: string, description: "The recipe the others are compared with (the main row's)."}
          planners:
            type: object
            description: "A recipe's planner where it is not the main one (a shorter search of the same trainings, say): recipe name to planner name; its variants must plan with it (evaluate.variant_readings)."
            default: {}
            additionalProperties: {type: string, x-robe-pattern: planners}
      scene_seed: {type: integer, minimum: 0, description: "Base seed of the evaluation's scenes (default: seed): another number draws a scene stream of its own, on the same models (their data and training follow seed), for a comparison on scenes no earlier choice saw."}
