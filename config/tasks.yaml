# The paper's experiments (PAPER.md section IV; DESIGN.md section 4), read by
# model::load_tasks.
#
#   world:   file under worlds/ (.world = SDF, .yaml = map_server map)
#   start:   robot spawn pose [x, y, yaw] in the world frame (m, m, rad).
#            The paper gives positions only; yaw 0 is what Gazebo's
#            spawn_model gives without -Y.
#   goal:    [x, y] (m)
#   episodes:            training episodes the paper ran in this world
#   paper_steps:         steps per episode of the trained models (Fig. 16);
#                        one step = one action held for one 0.2 s laser period
#   paper_path_length_m: path length of the trained models (real-scene test)
#   obstacles:           temporary obstacles spawned at run time (the
#                        real-scene test put boxes and bins into the corridor)
#                        or, with a motion, moving obstacles that sim_node
#                        adds itself (~task) and restarts at every reset:
#       motion: {kind: patrol, waypoints: [[x, y], ...], speed: [min, max],
#                closed: false (there and back) | true (round), random_phase: bool}
#       motion: {kind: random_walk, bounds: [[xmin, ymin], [xmax, ymax]],
#                speed: [min, max], legs: 8}
#     speeds in m/s; each reset draws a speed (and phase, and the walk's
#     corners) from the simulator's seed (model::motion).
#
# Obstacle layouts are not in the paper's text: see scripts/gen_worlds.py for
# how they were designed (straight start-goal segment blocked, detours with
# gaps >= 0.5 m, >= 0.4 m clearance around start and goal).
tasks:
  - name: discrete
    world: discrete.world
    start: [-2.5, -2.5, 0.0]
    goal: [2.0, 2.0]
    episodes: 200
    paper_steps: {pro_dueling: 235, dqn: 283}
    description: 7 x 7 m with twelve grey cylinders; three stand on the start-goal diagonal.

  - name: u_shape
    world: u_shape.world
    start: [-2.0, 0.0, 0.0]
    goal: [1.5, 1.5]
    episodes: 400
    paper_steps: {pro_dueling: 268, dqn: 298}
    description: 5 x 5 m with one U opening towards the start; the straight line ends at its back wall.

  - name: mixed1
    world: mixed1.world
    start: [-2.0, 2.0, 0.0]
    goal: [2.1, -2.0]
    episodes: 500
    paper_steps: {pro_dueling: 258, dqn: 311}
    description: 6 x 6 m with a straight wall across the start-goal line, a U trap beside its lower end, five cylinders.

  - name: mixed2
    world: mixed2.world
    start: [-2.0, -2.0, 0.0]
    goal: [2.5, 2.0]
    episodes: 500
    paper_steps: {pro_dueling: 302, dqn: 337}
    description: 6 x 6 m with a straight wall across the start-goal line, a U before the goal opening towards the start, five cylinders.

  - name: corridor
    world: corridor.yaml
    start: [-4.5, 0.0, 0.0]
    goal: [3.0, 0.0]
    episodes: 0
    paper_path_length_m: {pro_dueling: 7.835, dqn: 8.563}
    obstacles:
      - {name: temporary_box, shape: box, pose: [-2.0, 0.1, 0.3], size: [0.6, 0.4, 0.5]}
      - {name: temporary_bin, shape: cylinder, pose: [1.0, -0.1, 0.0], radius: 0.2, height: 0.6}
    description: >-
      Test only (no training): a 12 m x 2.5 m building corridor with three doors and a niche,
      from a map_server map, with two temporary obstacles on the start-goal line, driven by a
      model trained elsewhere, as in the paper's real-scene test.

  # Dynamic tasks (not in the paper; issue 12): moving obstacles on the
  # paper's layouts. Movers are 0.15 m cylinders, people 0.25 m.
  - name: mixed1_dynamic
    world: mixed1.world
    start: [-2.0, 2.0, 0.0]
    goal: [2.1, -2.0]
    episodes: 500
    obstacles:
      - name: mover_0
        shape: cylinder
        pose: [-1.12, 0.03, 0.0]
        radius: 0.15
        height: 0.5
        motion: {kind: patrol, waypoints: [[-0.01, 1.17]], speed: [0.15, 0.3], random_phase: true}
      - name: mover_1
        shape: cylinder
        pose: [0.11, -1.17, 0.0]
        radius: 0.15
        height: 0.5
        motion: {kind: patrol, waypoints: [[1.22, -0.03]], speed: [0.15, 0.3], random_phase: true}
      - name: mover_2
        shape: cylinder
        pose: [1.2, 0.2, 0.0]
        radius: 0.15
        height: 0.5
        motion: {kind: random_walk, bounds: [[1.0, 0.0], [1.4, 0.45]], speed: [0.1, 0.25], legs: 8}
    description: >-
      mixed1 with three moving cylinders: two sweep back and forth parallel to the wall
      across both detours (at 35 % and 65 % of the start-goal line), one wanders near the
      upper wall end; speeds and phases drawn from the seed at every reset.

  - name: corridor_people
    world: corridor.yaml
    start: [-4.5, 0.0, 0.0]
    goal: [3.0, 0.0]
    episodes: 0
    obstacles:
      - name: person_along_0
        shape: cylinder
        pose: [3.5, 0.65, 0.0]
        radius: 0.25
        height: 1.8
        motion: {kind: patrol, waypoints: [[-2.5, 0.65]], speed: [0.3, 0.5], random_phase: true}
      - name: person_along_1
        shape: cylinder
        pose: [-2.0, -0.65, 0.0]
        radius: 0.25
        height: 1.8
        motion: {kind: patrol, waypoints: [[2.5, -0.65]], speed: [0.3, 0.5], random_phase: true}
      - name: person_across
        shape: cylinder
        pose: [0.0, -0.8, 0.0]
        radius: 0.25
        height: 1.8
        motion: {kind: patrol, waypoints: [[0.0, 0.8]], speed: [0.2, 0.4], random_phase: true}
    description: >-
      Test only: the corridor with three people, two walking along it (one each way) and one
      crossing it, at speeds drawn from the seed; for navigate.launch task:=corridor_people.
