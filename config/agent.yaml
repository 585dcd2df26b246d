# Learner configuration (src/rl), what train.launch, the train_*.launch files,
# pd_train_sim and scripts/experiment.sh use unless given another file.
# Unknown keys are errors. A missing key takes its built-in default, which is
# the paper's protocol read literally (config/agent_paper.yaml); the ten
# values marked "NOT THE PAPER'S" below differ from it, for the reasons and
# measurements in the README ("Where we differ from the paper"): the paper's
# value is in each comment, and `config:=.../agent_paper.yaml` (launch files)
# or `--config config/agent_paper.yaml` (pd_train_sim, experiment.sh) restores
# all of them at once.

agent:
  # dqn | pro_dueling | dueling | per
  #   dqn:         plain head, uniform replay     (the paper's baseline)
  #   pro_dueling: dueling head, SumTree PER      (the paper's algorithm)
  #   dueling:     dueling head, uniform replay   (ablation)
  #   per:         plain head, SumTree PER        (ablation)
  algorithm: pro_dueling
  seed: 1
  hidden: [128, 64]            # Fig. 4: FC 128 -> FC 64
  aggregation: mean            # mean: Q = V + A - mean(A) (Wang et al.); sum: Eq. 4 literally
  optimizer:
    learning_rate: 1.0e-4      # Table II
    beta1: 0.9                 # PyTorch Adam defaults (paper silent)
    beta2: 0.999
    eps: 1.0e-8
    max_grad_norm: 10.0        # global-norm clipping; null = off
  loss: squared                # squared: 0.5 * delta^2 (Eq. 1); huber
  huber_delta: 1.0
  gamma: 0.99                  # NOT THE PAPER'S reading (0.999 read as gamma): Table II's "attenuation
                               #   factor" 0.999 is read as the epsilon decay per step below, and gamma
                               #   is ROBOTIS turtlebot3_machine_learning's 0.99
  batch_size: 128              # Table II "number of learning experiences per round"
  learning_starts: 128         # learn once the buffer holds one batch
  learn_every: 1               # one learning step per control step
  gradient_steps: 1            # gradient steps (batches) per learning step
  target_update_every: 1000    # learning steps between target-network copies
  target_tau: 1.0              # target <- tau * online + (1 - tau) * target at each update; 1 = hard copy
  n_step: 3                    # NOT THE PAPER'S (1): 3-step returns (Hessel et al. 2018)
  n_step_cut: never            # never | exploratory: end each n-step return before the first later action that is
                               #   not the greedy one (Watkins's Q(lambda)); not in the paper; measured, not shipped (README)
  double_dqn: false            # the paper has none
  act_average: null            # greedy actions from a moving average of the online network, this weight per
                               #   gradient step (Polyak averaging); null: the online network acts, the paper's
  eval_average: null           # the same average, for the greedy evaluations and the kept model only (training
                               #   acts with the online network); null: the online network is kept
  after_convergence:           # NOT THE PAPER'S (none): values that replace the ones above from the episode after
                               #   the run's first goal on (from_goals); also learning_rate, gradient_steps,
                               #   epsilon_end (for exploration.end), temperature (exploration.temperature),
                               #   n_step_cut and double_dqn; null: none, the paper's
    n_step: 5                  #   5-step returns from then on ...
    target_update_every: 500   #   ... and a target copy every 500 learning steps: fewer dips after converging
    from_goals: 1              #   switch after the run's 1st goal; null: once 18 of 20 episodes in a row reached
                               #   the goal (the README's convergence, the shipped switch of session 15)
  replay:
    capacity: 100000           # NOT THE PAPER'S (Table II: 10000, about 30 episodes): no forgetting
    alpha: 0.6                 # Schaul et al. 2016, proportional variant
    beta0: 0.4                 # Schaul et al. 2016
    beta_steps: 100000         # beta -> 1 linearly over this many learning steps
    epsilon: 1.0e-6            # added to |TD error|
    priority_clip: null        # cap on |TD error| for priorities; null = none
  exploration:
    kind: exponential          # exponential | linear
    unit: step                 # NOT THE PAPER'S reading (episode, decay 0.98): episode | step
    start: 1.0
    end: 0.05
    decay: 0.999               # per unit (exponential): Table II's "attenuation factor" 0.999, per step
    duration: 150              # units from start to end (linear)
    restart_after: 10          # NOT THE PAPER'S (null: never): training episodes in a row without a goal after
    restart_epsilon: 0.5       #   which epsilon starts again from restart_epsilon (README, "Where we differ")
    restart_from_goals: 20     #   ... only once this many training episodes reached the goal (null: from the start)
    hold_max: 50               # NOT THE PAPER'S (null: one step): an exploratory action is held for n steps,
    hold_exponent: 2.0         #   P(n) ~ n^-hold_exponent on 1..hold_max (Dabney et al. 2021; README, "Where we differ")
    hold_keeps_share: false    # true: holds start with probability epsilon / mean hold, so that epsilon stays
                               #   the share of exploratory steps (false: Dabney et al.'s epsilon per start)
    hold_until_goals: 20       #   hold only until this many training episodes reached the goal (null: always)
    hold_from_goals: null      #   hold only once this many training episodes reached the goal (null: from the start)
    temperature: null          # exploratory actions drawn from softmax(Q / T) of the acting network, not uniformly
                               #   (Boltzmann exploration; null: uniform, the paper's; measured, not shipped, README)
    late_end: 0.02             # NOT THE PAPER'S (null: end throughout): epsilon's floor once late_end_from_goals
    late_end_from_goals: 20    #   training episodes reached the goal, in place of end and after_convergence.epsilon_end

state:
  sectors: 12                  # 12 sector minima ...
  fov_deg: 180.0               # ... over the front 180 degrees (15 degrees each)
  normalize: true              # network input: ranges/range_max, D_g/distance_scale, theta/pi
  distance_scale: 5.0          # metres

reward:
  kind: null                   # paper (Eq. 5) | sparse; null = sparse for dqn, paper otherwise
  heading: 1.0                 # C: +C if |theta_g| < pi/2 else -C, every step
  goal: 1000.0                 # r_goal: NOT THE EARLIER CHOICE (200); the paper gives no value (a
                               #   positive integer); 1000 makes reaching the goal worth more than
                               #   collecting the heading reward C for ever (C / (1 - gamma) = 100)
  collision: -200.0            # r_collide
  goal_distance: 0.2           # c_d, metres
  collision_distance: 0.18     # c_o, metres from the laser at the robot centre
  use_contact: true            # a simulator contact also ends the episode as a collision
  scale: 0.005                 # rewards x this before learning (Q in units of ~1); records keep the units above
  shaping: none                # none | geodesic: learn from R + gamma*Phi(s') - Phi(s), Phi = -w * (distance
                               #   to the goal round the map's obstacles); Ng et al. 1999; not in the paper
  shaping_weight: 10.0         # w, reward units per metre
  late_heading: null           # C from the episode after the run's late_heading_from_goals-th goal on (null: C for
  late_heading_from_goals: null #  the whole run; not in the paper, whose C is any positive integer; README)

actions:                       # Table I
  linear_speed: 0.15           # m/s, constant
  angular_speeds: [-1.5, -0.75, 0.0, 0.75, 1.5]   # rad/s for actions 0..4

trainer:
  max_steps: 400               # Table II; reaching it is a timeout (truncation, bootstrapped)
  checkpoint_every: 1          # episodes between checkpoints
  eval_every: 10               # greedy run of the task every N episodes and at the end (0: never);
                               # model.safetensors is the network of the best one (goal, then fewest steps)
  eval_runs: 3                 # greedy runs per evaluation (each with other laser noise); all must reach the goal
  keep_within: 0.0             # a later evaluation whose mean steps are below (1 + this) x the fewest so far
                               # replaces the kept network (0: only fewer steps do; 0.05 measured, README)
  start_yaw_spread: 0.0        # training episodes start at the task's yaw + uniform [-this, this] rad (0: the
                               # paper's fixed start; evaluations always start there; not in the paper, README)
  start_yaw_until_goals: null  # draw start headings only until this many training episodes reached the goal
                               # (null: the whole run)
  hindsight_until_goals: 1     # NOT THE PAPER'S (none): a rescue from the heading-reward trap before the first
  hindsight_after_misses: 100  #   goal (README, "What the trap is"): once 100 training episodes in a row missed
                               #   the goal, and until 1 reached it, each missed episode is stored a second time
                               #   as if the goal had been where it ended (hindsight relabelling, Andrychowicz et
                               #   al. 2017, "final"); a run that finds its goal sooner is untouched.
                               #   hindsight_until_goals: null: never (the paper's)
  hindsight_after_timeouts: 20 #   NOT THE PAPER'S (session 27): the rescue also starts once 20 training episodes
                               #   in a row timed out with no goal yet, the trap's signature (a network wandering
                               #   without touching anything; a search still collides now and then); null: misses only
  timeout_terminal: false      # true: a timeout's last transition is stored as terminal (no bootstrap past the step
                               #   limit); false: a truncation (Pardo et al. 2018; ROBOTIS too); measured, README
