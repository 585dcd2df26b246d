//! Tests of the trainer: episodes, checkpoints and resumes, greedy
//! evaluations and the kept network, exploration restarts.

use super::*;
use crate::rl::agent::Algorithm;
use crate::rl::test_env::KinematicEnv;

mod switches;

fn small_cfg(algorithm: Algorithm) -> RlConfig {
    let mut c = RlConfig::default();
    c.agent.algorithm = algorithm;
    c.agent.hidden = [24, 16];
    c.agent.batch_size = 16;
    c.agent.learning_starts = 32;
    c.agent.target_update_every = 20;
    c.agent.replay.capacity = 300;
    c.agent.exploration.decay = 0.7;
    c.trainer.max_steps = 60;
    c
}

fn small_task() -> Task {
    Task { start: Pose2::new(-1.0, -1.0, 0.3), goal: [1.0, 1.0], max_steps: 60 }
}

fn small_env() -> KinematicEnv {
    KinematicEnv::new(3.0, vec![(0.0, 0.0, 0.3)])
}

fn temp_dir(tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("pd_rl_{tag}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn assert_same_agent(a: &Agent, b: &Agent) {
    assert_eq!(a.online().params(), b.online().params());
    assert_eq!(a.target().params(), b.target().params());
    assert_eq!(a.average.as_ref().map(|n| n.params()), b.average.as_ref().map(|n| n.params()));
    assert_eq!(a.learner.adam, b.learner.adam);
    assert_eq!(a.replay, b.replay);
    assert_eq!(a.counters(), b.counters());
    assert_eq!(a.rng, b.rng);
}

/// A record without its wall-clock fields, floats as bits.
type Stripped = (u32, u32, u64, Outcome, u64, Option<u64>, u64);

fn strip(r: &[EpisodeRecord]) -> Vec<Stripped> {
    r.iter()
        .map(|r| (r.episode, r.steps, r.total_reward.to_bits(), r.outcome, r.epsilon.to_bits(), r.mean_loss.map(f64::to_bits), r.learn_steps))
        .collect()
}

#[test]
fn geodesic_shaping_changes_learning_not_the_records() {
    let mut cfg = small_cfg(Algorithm::ProDueling);
    cfg.reward.shaping = Shaping::Geodesic;
    // Without the field the run says what is missing.
    let mut t = Trainer::new(cfg.clone(), small_task()).unwrap();
    let e = t.run(&mut small_env(), 1, &mut |_| Ok(()), None).unwrap_err();
    assert!(e.to_string().contains("reward.shaping"), "{e}");

    let open = World { name: "open".into(), models: Vec::new(), source: Default::default() };
    let field = shaping_field(&cfg, &open, small_task().goal, 0.105).expect("geodesic asks for a field");
    assert!(shaping_field(&small_cfg(Algorithm::ProDueling), &open, [0.0, 0.0], 0.105).is_none());
    let mut shaped = Trainer::new(cfg, small_task()).unwrap();
    shaped.set_shaping_field(Some(field));
    let mut plain = Trainer::new(small_cfg(Algorithm::ProDueling), small_task()).unwrap();
    shaped.run(&mut small_env(), 6, &mut |_| Ok(()), None).unwrap();
    plain.run(&mut small_env(), 6, &mut |_| Ok(()), None).unwrap();
    // Episode 0 is pure exploration: same actions, and the record keeps
    // the unshaped return.
    let (a, b) = (&shaped.records()[0], &plain.records()[0]);
    assert_eq!((a.steps, a.total_reward, a.outcome), (b.steps, b.total_reward, b.outcome));
    // What the agent learned from differs.
    let losses = |t: &Trainer| t.records().iter().map(|r| r.mean_loss).collect::<Vec<_>>();
    assert_ne!(losses(&shaped), losses(&plain));
}

#[test]
fn checkpoint_round_trip_continues_identically() {
    let mut averaged = small_cfg(Algorithm::ProDueling);
    averaged.agent.act_average = Some(0.1);
    let cases = [("pro_dueling", small_cfg(Algorithm::ProDueling)), ("dqn", small_cfg(Algorithm::Dqn)), ("act_average", averaged)];
    for (tag, cfg) in cases {
        let dir = temp_dir(&format!("ckpt_{tag}"));
        let path = dir.join("checkpoints/last.safetensors");
        let mut a = Trainer::new(cfg, small_task()).unwrap();
        a.set_checkpoint_path(Some(path.clone()));
        a.run(&mut small_env(), 5, &mut |_| Ok(()), None).unwrap();
        assert!(a.agent().counters().learn_steps > 0, "learning must have started");
        assert!(path.exists() && path.with_extension("json").exists());
        assert!(!dir.join("checkpoints/last.safetensors.tmp").exists());

        let mut b = Trainer::resume(&path).unwrap();
        assert_same_agent(&a.agent, &b.agent);
        assert_eq!(b.episodes_done(), 5);
        assert_eq!(strip(a.records()), strip(b.records()));
        assert_eq!(b.config(), a.config());

        // Same greedy actions on many states.
        for k in 0..50 {
            let s: Vec<f32> = (0..14).map(|i| ((k * 14 + i) as f32 * 0.77).sin().abs()).collect();
            assert_eq!(a.agent_mut().greedy(&s).unwrap(), b.agent_mut().greedy(&s).unwrap());
        }
        // Training continues bit-identically.
        a.run(&mut small_env(), 9, &mut |_| Ok(()), None).unwrap();
        b.run(&mut small_env(), 9, &mut |_| Ok(()), None).unwrap();
        assert_same_agent(&a.agent, &b.agent);
        assert_eq!(strip(a.records()), strip(b.records()));
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// `exploration.restart_after`: after every 3 timeouts in a row epsilon
/// starts again from `restart_epsilon`; the restart is in the checkpoint,
/// so a resumed run goes on identically.
#[test]
fn episodes_without_a_goal_restart_exploration_across_a_resume() {
    let dir = temp_dir("restart");
    let path = dir.join("checkpoints/last.safetensors");
    let mut cfg = small_cfg(Algorithm::ProDueling);
    cfg.agent.exploration.unit = crate::rl::schedule::DecayUnit::Step;
    cfg.agent.exploration.decay = 0.9;
    cfg.agent.exploration.restart_after = Some(3);
    cfg.agent.exploration.restart_epsilon = 0.5;
    cfg.trainer.eval_every = 0;
    // A goal out of reach in 8 steps: every episode times out.
    let task = Task { start: Pose2::new(-1.0, -1.0, 0.3), goal: [1.0, 1.0], max_steps: 8 };
    let env = || KinematicEnv::new(3.0, vec![]);
    let mut a = Trainer::new(cfg.clone(), task).unwrap();
    a.set_checkpoint_path(Some(path.clone()));
    a.run(&mut env(), 4, &mut |_| Ok(()), None).unwrap();
    let mut b = Trainer::resume(&path).unwrap();
    assert_eq!(b.agent().counters(), a.agent().counters());
    a.run(&mut env(), 7, &mut |_| Ok(()), None).unwrap();
    b.run(&mut env(), 7, &mut |_| Ok(()), None).unwrap();
    assert!(a.records().iter().all(|r| r.outcome == Outcome::Timeout && r.steps == 8));
    let eps: Vec<f64> = a.records().iter().map(|r| r.epsilon).collect();
    assert_eq!(eps[0], 1.0);
    assert!((eps[1] - 0.9f64.powi(8)).abs() < 1e-12, "{eps:?}");
    assert_eq!((eps[3], eps[6]), (0.5, 0.5), "restarted after episodes 3 and 6: {eps:?}");
    assert!((eps[4] - 0.5 * 0.9f64.powi(8)).abs() < 1e-12, "{eps:?}");
    assert_eq!(strip(a.records()), strip(b.records()));
    assert_same_agent(&a.agent, &b.agent);
    // `restart_from_goals: 1`: no restart before the first goal, then the
    // same count of misses from it.
    cfg.agent.exploration.restart_from_goals = Some(1);
    let mut c = Trainer::new(cfg, task).unwrap();
    c.run(&mut env(), 4, &mut |_| Ok(()), None).unwrap();
    c.records[0].outcome = Outcome::Goal; // as if episode 0 had reached the goal
    c.run(&mut env(), 8, &mut |_| Ok(()), None).unwrap();
    let eps: Vec<f64> = c.records().iter().map(|r| r.epsilon).collect();
    assert!(eps[1..7].iter().all(|e| *e < 0.5), "no restart while the run had no goal, nor 3 misses after it: {eps:?}");
    assert_eq!(eps[7], 0.5, "restarted after the 6th miss since the goal: {eps:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn eval_point_order() {
    let p = |outcome, steps| {
        let goals = if outcome == Outcome::Goal { 3 } else { 2 };
        EvalPoint { episode: 0, runs: 3, goals, outcome, steps, total_reward: 0.0, path_length_m: 0.0, goal_steps: None }
    };
    // Within 0: fewer steps than every earlier goal.
    assert!(p(Outcome::Goal, 90.0).beats(None, 0.0));
    assert!(!p(Outcome::Timeout, 400.0).beats(None, 0.0), "only goals in every run can be kept");
    assert!(p(Outcome::Goal, 90.0).beats(Some(91.0), 0.0));
    assert!(!p(Outcome::Goal, 90.0).beats(Some(90.0), 0.0), "a tie keeps the earlier network");
    assert!(!p(Outcome::Goal, 90.0).beats(Some(50.0), 0.0));
    // Within 5 %: a later network up to 5 % longer than the shortest so far replaces it.
    assert!(p(Outcome::Goal, 90.0).beats(Some(90.0), 0.05));
    assert!(p(Outcome::Goal, 104.9).beats(Some(100.0), 0.05));
    assert!(!p(Outcome::Goal, 105.0).beats(Some(100.0), 0.05));
    assert!(!p(Outcome::Collision, 5.0).beats(Some(300.0), 0.05));
    // Only evaluations that reached the goal in every run set the bar.
    let evals = [p(Outcome::Collision, 50.0), p(Outcome::Goal, 120.0), p(Outcome::Goal, 100.0), p(Outcome::Timeout, 400.0)];
    assert_eq!(fewest_goal_steps(&evals), Some(100.0));
    assert_eq!(fewest_goal_steps(&evals[..1]), None);
    assert!(p(Outcome::Goal, 300.0).beats(fewest_goal_steps(&evals[..1]), 0.0));
    assert_eq!(
        p(Outcome::Goal, 250.6).to_string(),
        "greedy runs after 0 episodes: 3/3 reached the goal, mean 251 steps, 0.00 m"
    );
    // Two 290-step goals and a collision after 95 steps: the goals' own
    // mean is in the line, so 225 does not read like a shorter way.
    let partial = EvalPoint { goal_steps: Some(289.5), ..p(Outcome::Collision, 224.67) };
    assert_eq!(
        partial.to_string(),
        "greedy runs after 0 episodes: 2/3 reached the goal (in 290 steps), mean 225 steps, 0.00 m"
    );
}

/// A trainer whose task's goal is one step ahead, evaluated every 5
/// episodes with 2 greedy runs, with `keep_within`.
fn one_step_goal_trainer(keep_within: f64) -> Trainer {
    let mut cfg = small_cfg(Algorithm::ProDueling);
    cfg.trainer.eval_every = 5;
    cfg.trainer.eval_runs = 2;
    cfg.trainer.keep_within = keep_within;
    cfg.agent.learning_starts = 4;
    cfg.agent.batch_size = 4;
    let task = Task { start: Pose2::new(0.0, 0.0, 0.0), goal: [0.22, 0.0], max_steps: 60 };
    Trainer::new(cfg, task).unwrap()
}

/// With `keep_within` above 0, each later evaluation nearly as short as
/// the shortest so far takes over: here every goal is one step, so the
/// kept network is that of the last evaluation that reached it, and
/// `evals.csv` marks each one that took over.
#[test]
fn a_later_network_nearly_as_short_replaces_the_kept_one() {
    let mut tr = one_step_goal_trainer(0.05);
    tr.run(&mut KinematicEnv::new(3.0, vec![]), 32, &mut |_| Ok(()), None).unwrap();
    let goals: Vec<&EvalPoint> = tr.evals().iter().filter(|e| e.outcome == Outcome::Goal).collect();
    assert!(goals.len() >= 2, "fewer than two greedy runs reached the goal: {:?}", tr.evals());
    assert!(goals.iter().all(|e| e.steps == 1.0 && e.goal_steps == Some(1.0)));
    // goal_steps counts only the runs that reached the goal: one step each.
    for e in tr.evals() {
        assert_eq!(e.goal_steps, (e.goals > 0).then_some(1.0), "{e:?}");
    }

    assert_eq!(tr.best(), goals.last().copied());
    let rows = crate::report::eval_rows(tr.evals(), 0.05);
    let marked: Vec<u32> = rows.iter().filter(|r| r.best).map(|r| r.episode).collect();
    assert_eq!(marked, goals.iter().map(|e| e.episode).collect::<Vec<_>>());
    let strict = crate::report::eval_rows(tr.evals(), 0.0);
    assert_eq!(strict.iter().filter(|r| r.best).count(), 1, "with keep_within 0 only the first goal is marked");
}

/// An evaluation in which some runs miss the goal records the goals' own
/// mean steps (`goal_steps`) beside the mean over every run (`steps`),
/// and `evals.csv` carries both.
#[test]
fn an_evaluation_records_the_mean_steps_of_its_goals_apart() {
    let mut tr = one_step_goal_trainer(0.0);
    // Every second reset starts 1.2 m from the goal instead of one step
    // from it, so each 2-run evaluation has one run that reaches the goal
    // in one step and one that does not.
    let far = |i: usize, start: Pose2| if i % 2 == 1 { Pose2::new(-1.0, 0.0, 0.0) } else { start };
    let mut env = RecordingStarts { inner: KinematicEnv::new(3.0, vec![]), starts: Vec::new(), start_for: far };
    tr.run(&mut env, 12, &mut |_| Ok(()), None).unwrap();
    let partial: Vec<&EvalPoint> = tr.evals().iter().filter(|e| e.goals > 0 && e.goals < e.runs).collect();
    assert!(!partial.is_empty(), "no evaluation had both a goal and a miss: {:?}", tr.evals());
    for e in &partial {
        assert_eq!(e.goal_steps, Some(1.0), "{e:?}");
        assert!(e.steps > 1.0, "the missed run counts in steps: {e:?}");
        assert!(e.to_string().contains("(in 1 steps)"), "{e}");
    }
    for e in tr.evals().iter().filter(|e| e.goals == 0) {
        assert_eq!(e.goal_steps, None, "{e:?}");
    }
    let dir = temp_dir("goal_steps");
    let run = crate::report::RunDir::create(dir.join("run"), &serde_json::json!({})).unwrap();
    run.write_evals(&crate::report::eval_rows(tr.evals(), 0.0)).unwrap();
    let text = std::fs::read_to_string(dir.join("run/evals.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("episode,runs,goals,outcome,steps,return,path_length_m,best,goal_steps"));
    let row = lines.find(|l| l.starts_with(&format!("{},", partial[0].episode))).unwrap();
    assert!(row.ends_with(",1"), "{row}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn greedy_runs_keep_the_best_network_across_a_resume() {
    let dir = temp_dir("best");
    let path = dir.join("checkpoints/last.safetensors");
    // A goal one step ahead: every greedy run reaches it in one step, so
    // with keep_within 0 the first evaluation stays the best (a tie
    // keeps the earlier network) while learning goes on changing the
    // network.
    let env = || KinematicEnv::new(3.0, vec![]);
    let mut tr = one_step_goal_trainer(0.0);
    tr.set_checkpoint_path(Some(path.clone()));
    let mut seen = Vec::new();
    tr.run(&mut env(), 32, &mut |p| {
        if let Progress::Eval { point, best } = p {
            seen.push((point.episode, best));
        }
        Ok(())
    }, None)
    .unwrap();
    // Every 3 episodes and at the end of the run, reported and kept.
    let at: Vec<u32> = tr.evals().iter().map(|e| e.episode).collect();
    assert_eq!(at, vec![5, 10, 15, 20, 25, 30, 32]);
    assert_eq!(seen.iter().map(|s| s.0).collect::<Vec<_>>(), at);
    // The kept network is the first of the fewest-step goals.
    let goals: Vec<&EvalPoint> = tr.evals().iter().filter(|e| e.outcome == Outcome::Goal).collect();
    assert!(!goals.is_empty(), "the greedy policy never reached the goal: {:?}", tr.evals());
    assert!(tr.evals().iter().all(|e| e.runs == 2 && (e.outcome == Outcome::Goal) == (e.goals == 2)));
    let min = goals.iter().map(|e| e.steps).fold(f64::INFINITY, f64::min);
    let first = (*goals.iter().find(|e| e.steps == min).unwrap()).clone();
    assert_eq!((first.episode, first.steps), (5, 1.0));
    assert_ne!(tr.agent().online().params(), &tr.best.as_ref().unwrap().1[..], "learning went on after the kept network");
    assert_eq!(tr.best(), Some(&first));
    assert_eq!(seen.iter().filter(|s| s.1).last().unwrap().0, first.episode);
    // Driving the kept network again (the environment is deterministic)
    // gives the same run; the agent itself is untouched.
    let before = tr.agent().online().params().to_vec();
    let again = tr.evaluate_best(&mut env()).unwrap();
    assert_eq!((again.outcome, f64::from(again.steps)), (first.outcome, first.steps));
    assert_eq!(tr.agent().online().params(), &before[..]);
    // The model file holds the kept network.
    let model = dir.join("model.safetensors");
    assert!(tr.save_best_model(&model).unwrap());
    let (net, _) = crate::rl::checkpoint::load_network(&model).unwrap();
    assert_eq!(net.params(), &tr.best.as_ref().unwrap().1[..]);
    // A resumed trainer has the same greedy runs and best network, and
    // makes no greedy run twice.
    let mut back = Trainer::resume(&path).unwrap();
    assert_eq!(back.evals(), tr.evals());
    assert_eq!(back.best, tr.best);
    back.run(&mut env(), 32, &mut |_| Ok(()), None).unwrap();
    assert_eq!(back.evals().len(), 7);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_same_state_gives_the_same_file_bytes() {
    let dir = temp_dir("bytes");
    let mut tr = Trainer::new(small_cfg(Algorithm::ProDueling), small_task()).unwrap();
    tr.run(&mut small_env(), 3, &mut |_| Ok(()), None).unwrap();
    // safetensors takes the metadata as a HashMap, whose order differs
    // between maps; five writes would almost surely differ without the
    // sorted header.
    let (ck0, m0) = (dir.join("c0.safetensors"), dir.join("m0.safetensors"));
    tr.save_checkpoint(&ck0).unwrap();
    tr.save_model(&m0).unwrap();
    for k in 1..5 {
        let (ck, m) = (dir.join(format!("c{k}.safetensors")), dir.join(format!("m{k}.safetensors")));
        tr.save_checkpoint(&ck).unwrap();
        tr.save_model(&m).unwrap();
        assert_eq!(std::fs::read(&ck).unwrap(), std::fs::read(&ck0).unwrap());
        assert_eq!(std::fs::read(&m).unwrap(), std::fs::read(&m0).unwrap());
    }
    // Still a valid safetensors file, data aligned to 8 bytes, keys sorted.
    let bytes = std::fs::read(&ck0).unwrap();
    let n = u64::from_le_bytes(bytes[..8].try_into().unwrap()) as usize;
    assert_eq!(n % 8, 0);
    let header = std::str::from_utf8(&bytes[8..8 + n]).unwrap();
    let (c, f, s) = (header.find("\"config\"").unwrap(), header.find("\"format\"").unwrap(), header.find("\"state\"").unwrap());
    assert!(c < f && f < s, "metadata keys not sorted: {}", &header[..80]);
    assert!(header.find("\"adam.exp_avg.fc1.bias\"").unwrap() < header.find("\"online.fc1.bias\"").unwrap());
    let st = safetensors::SafeTensors::deserialize(&bytes).unwrap();
    assert!(st.names().contains(&"replay.states"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Overwrites every value of tensor `name` in the safetensors file at
/// `path` with NaN.
fn poison(path: &Path, name: &str) {
    let mut bytes = std::fs::read(path).unwrap();
    let (start, len) = {
        let st = safetensors::SafeTensors::deserialize(&bytes).unwrap();
        let data = st.tensor(name).unwrap().data();
        (data.as_ptr() as usize - bytes.as_ptr() as usize, data.len())
    };
    for c in bytes[start..start + len].chunks_exact_mut(4) {
        c.copy_from_slice(&f32::NAN.to_le_bytes());
    }
    std::fs::write(path, bytes).unwrap();
}

#[test]
fn non_finite_checkpoints_and_models_are_refused_by_name() {
    let dir = temp_dir("nan");
    let mut tr = Trainer::new(small_cfg(Algorithm::ProDueling), small_task()).unwrap();
    tr.run(&mut small_env(), 2, &mut |_| Ok(()), None).unwrap();
    for tensor in ["online.fc1.weight", "target.advantage.bias", "adam.exp_avg_sq.fc2.weight", "replay.rewards", "replay.states"] {
        let ck = dir.join("ck.safetensors");
        tr.save_checkpoint(&ck).unwrap();
        poison(&ck, tensor);
        // Before: an index-out-of-bounds panic in the first train step.
        let e = Trainer::resume(&ck).err().expect("a NaN checkpoint must not load").to_string();
        assert!(e.contains("ck.safetensors") && e.contains(tensor) && e.contains("non-finite"), "{e}");
        assert_eq!(e.lines().count(), 1, "{e}");
    }
    let m = dir.join("model.safetensors");
    tr.save_model(&m).unwrap();
    poison(&m, "online.fc2.weight");
    let e = crate::rl::Policy::load(&m).err().expect("a NaN model must not load").to_string();
    assert!(e.contains("model.safetensors") && e.contains("online.fc2.weight") && e.contains("non-finite"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_averaged_run_keeps_and_saves_its_acting_network() {
    let dir = temp_dir("act_average");
    let mut cfg = small_cfg(Algorithm::ProDueling);
    cfg.agent.act_average = Some(0.05);
    cfg.trainer.eval_every = 1;
    let mut tr = Trainer::new(cfg, small_task()).unwrap();
    tr.run(&mut small_env(), 4, &mut |_| Ok(()), None).unwrap();
    let acting = tr.agent().evaluated().params().to_vec();
    assert_ne!(&acting[..], tr.agent().online().params(), "the average lags the online network");
    let (model, ck) = (dir.join("model.safetensors"), dir.join("ck.safetensors"));
    tr.save_model(&model).unwrap();
    tr.save_checkpoint(&ck).unwrap();
    for path in [&model, &ck] {
        let (net, _) = crate::rl::checkpoint::load_network(path).unwrap();
        assert_eq!(net.params(), &acting[..], "{}", path.display());
    }
    // The kept network of a goal evaluation is the acting one.
    let mut one = one_step_goal_trainer(0.05);
    one.cfg.agent.act_average = Some(0.05);
    let mut one = Trainer::new(one.cfg.clone(), one.task).unwrap();
    let mut env = KinematicEnv::new(3.0, vec![]);
    one.run(&mut env, 12, &mut |_| Ok(()), None).unwrap();
    assert_ne!(one.agent().evaluated().params(), one.agent().online().params());
    assert!(one.periodic_eval(&mut env).unwrap(), "a one-step goal is kept: {:?}", one.evals());
    assert_eq!(&one.best.as_ref().unwrap().1[..], one.agent().evaluated().params());
    let _ = std::fs::remove_dir_all(&dir);
}

/// `eval_average` changes what is evaluated and kept, not what is learnt:
/// in a noiseless world the training episodes are those of a run without it.
#[test]
fn an_evaluated_average_is_kept_without_changing_the_training() {
    let mut cfg = small_cfg(Algorithm::ProDueling);
    cfg.trainer.eval_every = 2;
    let mut plain = Trainer::new(cfg.clone(), small_task()).unwrap();
    cfg.agent.eval_average = Some(0.05);
    let mut averaged = Trainer::new(cfg, small_task()).unwrap();
    plain.run(&mut small_env(), 8, &mut |_| Ok(()), None).unwrap();
    averaged.run(&mut small_env(), 8, &mut |_| Ok(()), None).unwrap();
    assert_eq!(strip(plain.records()), strip(averaged.records()));
    assert_eq!(plain.agent().online().params(), averaged.agent().online().params());
    let (p, a) = (plain.agent(), averaged.agent());
    assert_ne!(a.evaluated().params(), a.online().params());
    assert!(std::ptr::eq(p.evaluated(), p.online()));
    let dir = temp_dir("eval_average");
    let model = dir.join("model.safetensors");
    averaged.save_model(&model).unwrap();
    let (net, _) = crate::rl::checkpoint::load_network(&model).unwrap();
    assert_eq!(net.params(), averaged.agent().evaluated().params());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn model_file_loads_as_policy() {
    let dir = temp_dir("model");
    let mut tr = Trainer::new(small_cfg(Algorithm::ProDueling), small_task()).unwrap();
    tr.run(&mut small_env(), 2, &mut |_| Ok(()), None).unwrap();
    let path = dir.join("model.safetensors");
    tr.save_model(&path).unwrap();
    let mut policy = crate::rl::Policy::load(&path).unwrap();
    let mut env = small_env();
    let obs = env.reset(small_task().start, small_task().goal).unwrap();
    let d = policy.decide(&obs, small_task().goal).unwrap();
    let mut logic = TaskLogic::new(tr.config()).unwrap();
    let mut s = vec![0.0; 14];
    logic.observe(&obs, small_task().goal, &mut s).unwrap();
    assert_eq!(d.action, tr.agent_mut().greedy(&s).unwrap());
    assert_eq!((d.linear, d.angular), tr.config().actions.command(d.action).unwrap());
    assert_eq!(d.done, None);
    // The tensor names a PyTorch user sees.
    let bytes = std::fs::read(&path).unwrap();
    let st = safetensors::SafeTensors::deserialize(&bytes).unwrap();
    let mut names = st.names();
    names.sort();
    assert_eq!(
        names,
        vec![
            "online.advantage.bias",
            "online.advantage.weight",
            "online.fc1.bias",
            "online.fc1.weight",
            "online.fc2.bias",
            "online.fc2.weight",
            "online.value.bias",
            "online.value.weight"
        ]
    );
    // A policy can also be read from a checkpoint.
    let ck = dir.join("ck.safetensors");
    tr.save_checkpoint(&ck).unwrap();
    let mut p2 = crate::rl::Policy::load(&ck).unwrap();
    assert_eq!(p2.decide(&obs, small_task().goal).unwrap().action, d.action);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_checkpoints_are_named_errors() {
    let dir = temp_dir("badck");
    let missing = dir.join("nope.safetensors");
    assert!(matches!(Trainer::resume(&missing), Err(RlError::Io { .. })));
    let junk = dir.join("junk.safetensors");
    std::fs::write(&junk, b"not a safetensors file at all").unwrap();
    assert!(matches!(Trainer::resume(&junk), Err(RlError::Checkpoint { .. })));
    // A model file is not a checkpoint.
    let tr = Trainer::new(small_cfg(Algorithm::Dqn), small_task()).unwrap();
    let model = dir.join("model.safetensors");
    tr.save_model(&model).unwrap();
    match Trainer::resume(&model) {
        Err(RlError::Checkpoint { path, reason }) => {
            assert_eq!(path, model);
            assert!(reason.contains("format"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn episodes_end_and_timeouts_bootstrap() {
    // Collision: drive straight into the wall of a small arena.
    let mut c = small_cfg(Algorithm::ProDueling);
    c.agent.exploration.start = 0.0;
    c.agent.exploration.end = 0.0;
    let task = Task { start: Pose2::new(0.0, 0.0, 0.0), goal: [-0.9, 0.0], max_steps: 60 };
    let mut tr = Trainer::new(c.clone(), task).unwrap();
    let mut env = KinematicEnv::new(1.0, vec![]);
    let rec = tr.run_episode(&mut env).unwrap();
    assert_ne!(rec.outcome, Outcome::Goal);
    let store = tr.agent().replay().store();
    let last = store.len() - 1;
    match rec.outcome {
        Outcome::Collision => assert_eq!(store.terminals[last], 1),
        Outcome::Timeout => {
            assert_eq!(rec.steps, 60);
            // Truncation: stored as non-terminal so the target bootstraps.
            assert_eq!(store.terminals[last], 0);
        }
        Outcome::Goal => unreachable!(),
    }
    // Goal: start inside the goal radius of a goal straight ahead.
    let near = Task { start: Pose2::new(0.0, 0.0, 0.0), goal: [0.22, 0.0], max_steps: 60 };
    let mut tr = Trainer::new(c.clone(), near).unwrap();
    let rec = tr.run_episode(&mut KinematicEnv::new(3.0, vec![])).unwrap();
    assert_eq!((rec.outcome, rec.steps), (Outcome::Goal, 1));
    // The record is in paper units (C + r_goal), the replay in learning units.
    assert_eq!(rec.total_reward, 201.0);
    let store = tr.agent().replay().store();
    assert_eq!(store.terminals[0], 1);
    assert_eq!(store.rewards[0], (201.0 * 0.005) as f32);
    // Timeout: a 3-step limit in an open arena.
    let short = Task { start: Pose2::new(0.0, 0.0, 0.0), goal: [1.0, 1.0], max_steps: 3 };
    let mut tr = Trainer::new(c.clone(), short).unwrap();
    let rec = tr.run_episode(&mut KinematicEnv::new(3.0, vec![])).unwrap();
    assert_eq!((rec.outcome, rec.steps), (Outcome::Timeout, 3));
    assert_eq!(tr.agent().replay().store().terminals[..3], [0, 0, 0]);
    // Chords of arcs of 0.03 m: slightly shorter than 0.09 m when turning.
    assert!(rec.path_length_m > 0.089 && rec.path_length_m <= 0.09 + 1e-9, "{}", rec.path_length_m);
    // trainer.timeout_terminal: the same episode, its last step terminal
    // (and with 2-step returns, every step whose return reaches the limit).
    for (n_step, terminals, horizons) in [(1, [0, 0, 1], [1, 1, 1]), (2, [0, 1, 1], [2, 2, 1])] {
        let mut c = c.clone();
        c.trainer.timeout_terminal = true;
        c.agent.n_step = n_step;
        let mut tr = Trainer::new(c, short).unwrap();
        let again = tr.run_episode(&mut KinematicEnv::new(3.0, vec![])).unwrap();
        assert_eq!((again.outcome, again.steps, again.total_reward), (Outcome::Timeout, 3, rec.total_reward));
        let store = tr.agent().replay().store();
        assert_eq!((store.len(), &store.terminals[..3], &store.horizons[..3]), (3, &terminals[..], &horizons[..]), "n_step {n_step}");
    }
}

#[test]
fn stop_flag_drops_partial_episode() {
    let stop = AtomicBool::new(false);
    let mut tr = Trainer::new(small_cfg(Algorithm::Dqn), small_task()).unwrap();
    let mut n = 0;
    let s = tr
        .run(&mut small_env(), 10, &mut |_| {
            n += 1;
            if n == 2 {
                stop.store(true, Ordering::Relaxed);
            }
            Ok(())
        }, Some(&stop))
        .unwrap();
    assert_eq!(s, RunEnd { episodes_run: 2, stopped: true });
    assert_eq!(tr.episodes_done(), 2);
    assert_eq!(tr.agent().counters().episodes, 2);
    // A failing callback stops the run with its error.
    let mut tr = Trainer::new(small_cfg(Algorithm::Dqn), small_task()).unwrap();
    let r = tr.run(&mut small_env(), 3, &mut |p| match p {
        Progress::Episode(rec) => Err(RlError::Callback { episode: rec.episode, message: "disk full".into() }),
        Progress::Eval { .. } => Ok(()),
    }, None);
    assert!(matches!(r, Err(RlError::Callback { episode: 0, .. })));
}

/// An environment that remembers the start each reset asked for, and
/// starts the robot at `start_for(reset index from 0, that start)`.
struct RecordingStarts {
    inner: KinematicEnv,
    starts: Vec<Pose2>,
    start_for: fn(usize, Pose2) -> Pose2,
}

fn asked(_: usize, start: Pose2) -> Pose2 {
    start
}

impl RobotEnv for RecordingStarts {
    fn reset(&mut self, start: Pose2, goal: [f64; 2]) -> Result<crate::rl::Observation, crate::rl::EnvError> {
        let at = (self.start_for)(self.starts.len(), start);
        self.starts.push(start);
        self.inner.reset(at, goal)
    }
    fn start_step(&mut self, linear: f64, angular: f64) -> Result<(), crate::rl::EnvError> {
        self.inner.start_step(linear, angular)
    }
    fn finish_step(&mut self) -> Result<crate::rl::Observation, crate::rl::EnvError> {
        self.inner.finish_step()
    }
}

#[test]
fn training_episodes_start_at_random_headings_and_evaluations_at_the_tasks() {
    let mut cfg = small_cfg(Algorithm::ProDueling);
    cfg.trainer.start_yaw_spread = 1.0;
    cfg.trainer.eval_every = 0; // only training episodes reset below
    let task = small_task();
    let mut env = RecordingStarts { inner: small_env(), starts: Vec::new(), start_for: asked };
    let mut t = Trainer::new(cfg.clone(), task).unwrap();
    t.run(&mut env, 8, &mut |_| Ok(()), None).unwrap();
    assert_eq!(env.starts.len(), 8);
    for s in &env.starts {
        assert_eq!((s.x, s.y), (task.start.x, task.start.y), "only the heading is drawn");
        assert!((s.yaw - task.start.yaw).abs() <= 1.0, "yaw {} outside 0.3 +- 1", s.yaw);
    }
    let mut yaws: Vec<u64> = env.starts.iter().map(|s| s.yaw.to_bits()).collect();
    yaws.dedup();
    assert_eq!(yaws.len(), 8, "every episode draws its own heading: {:?}", env.starts);
    // The same seed draws the same headings.
    let mut again = RecordingStarts { inner: small_env(), starts: Vec::new(), start_for: asked };
    Trainer::new(cfg.clone(), task).unwrap().run(&mut again, 8, &mut |_| Ok(()), None).unwrap();
    assert_eq!(again.starts, env.starts);
    // A greedy evaluation starts where the task says.
    env.starts.clear();
    t.evaluate(&mut env).unwrap();
    assert_eq!(env.starts, vec![task.start]);
    // A resumed run draws the headings the uninterrupted one drew.
    let dir = temp_dir("start_yaw");
    let ck = dir.join("checkpoint");
    let mut first = RecordingStarts { inner: small_env(), starts: Vec::new(), start_for: asked };
    let mut r = Trainer::new(cfg.clone(), task).unwrap();
    r.run(&mut first, 5, &mut |_| Ok(()), None).unwrap();
    r.save_checkpoint(&ck).unwrap();
    let mut r = Trainer::resume(&ck).unwrap();
    r.run(&mut first, 8, &mut |_| Ok(()), None).unwrap();
    assert_eq!(first.starts, again.starts);
    let _ = std::fs::remove_dir_all(&dir);
    // Spread 0 draws nothing: every episode starts at the task's pose.
    cfg.trainer.start_yaw_spread = 0.0;
    let mut zero = RecordingStarts { inner: small_env(), starts: Vec::new(), start_for: asked };
    Trainer::new(cfg.clone(), task).unwrap().run(&mut zero, 4, &mut |_| Ok(()), None).unwrap();
    assert!(zero.starts.iter().all(|s| *s == task.start));
    // With start_yaw_until_goals, only until that many episodes reached the goal.
    cfg.trainer.start_yaw_spread = 1.0;
    cfg.trainer.start_yaw_until_goals = Some(1);
    let mut gated = RecordingStarts { inner: small_env(), starts: Vec::new(), start_for: asked };
    let mut g = Trainer::new(cfg.clone(), task).unwrap();
    g.run(&mut gated, 3, &mut |_| Ok(()), None).unwrap();
    assert!(g.records().iter().all(|r| r.outcome != Outcome::Goal), "the small task takes longer to learn");
    assert!(gated.starts.iter().all(|s| s.yaw != task.start.yaw), "no goal yet: drawn headings");
    g.records[1].outcome = Outcome::Goal; // as if episode 1 had reached the goal
    gated.starts.clear();
    g.run(&mut gated, 6, &mut |_| Ok(()), None).unwrap();
    assert_eq!(gated.starts, vec![task.start; 3], "after the first goal every episode starts at the task's pose");
    cfg.trainer.start_yaw_spread = 4.0;
    assert!(Trainer::new(cfg, task).unwrap_err().to_string().contains("trainer.start_yaw_spread"));
}

/// `agent.after_convergence` takes over in the episode after the first
/// converged window, and a run resumed from a checkpoint written after
/// the switch (5-step transitions in its replay, n_step 3 in its config)
/// goes on as the uninterrupted run.
#[test]
fn after_convergence_takes_over_and_survives_a_resume() {
    let mut cfg = small_cfg(Algorithm::ProDueling);
    cfg.agent.n_step = 3;
    cfg.agent.after_convergence = Some(crate::rl::AfterConvergence { n_step: Some(5), target_update_every: Some(7), learning_rate: Some(2e-4), gradient_steps: Some(2), epsilon_end: Some(0.02), from_goals: None, n_step_cut: None, double_dqn: None, temperature: Some(0.5) });
    cfg.trainer.eval_every = 0;
    let mut t = Trainer::new(cfg.clone(), small_task()).unwrap();
    t.run(&mut small_env(), 20, &mut |_| Ok(()), None).unwrap();
    assert!(!has_converged(t.records()) && !t.agent.switched(), "the small task has not converged by itself");
    // As if episodes 0-17 had reached the goal: 18 of the first 20.
    for r in &mut t.records[..18] {
        r.outcome = Outcome::Goal;
    }
    assert!(has_converged(t.records()));
    assert!(!t.agent.switched(), "the switch happens at the next episode's start");
    let dir = temp_dir("after_convergence");
    let ck = dir.join("checkpoint");
    t.save_checkpoint(&ck).unwrap();
    let mut straight = t.clone();
    straight.run(&mut small_env(), 24, &mut |_| Ok(()), None).unwrap();
    assert!(straight.agent.switched());
    assert_eq!(straight.agent.epsilon(), 0.02, "after_convergence.epsilon_end, not exploration.end");
    let longest = straight.agent.replay.store_mut().horizons.iter().copied().max().unwrap();
    assert_eq!(longest, 5, "5-step transitions after the switch");
    let mut resumed = Trainer::resume(&ck).unwrap();
    resumed.run(&mut small_env(), 22, &mut |_| Ok(()), None).unwrap();
    resumed.save_checkpoint(&ck).unwrap();
    let mut resumed = Trainer::resume(&ck).unwrap();
    resumed.run(&mut small_env(), 24, &mut |_| Ok(()), None).unwrap();
    assert_eq!(strip(resumed.records()), strip(straight.records()));
    assert_same_agent(&resumed.agent, &straight.agent);
    let _ = std::fs::remove_dir_all(&dir);
}

/// `trainer.hindsight_until_goals`: an episode that missed the goal is
/// stored again with the goal where it ended (a timeout) or 10 steps before
/// its end (a collision), Eq. 5 for that goal, cut at the first step within
/// `c_d`; no counter moves.
#[test]
fn hindsight_stores_a_missed_episode_again_with_the_goal_where_it_ended() {
    let mut cfg = small_cfg(Algorithm::ProDueling);
    cfg.agent.n_step = 1;
    cfg.trainer.hindsight_until_goals = Some(1);
    let mut t = Trainer::new(cfg, small_task()).unwrap();
    // 20 steps straight on from the task's start: 0.6 m along its heading.
    let mut env = small_env();
    let mut trace = vec![env.reset(small_task().start, small_task().goal).unwrap()];
    for _ in 0..20 {
        trace.push(env.step(0.15, 0.0).unwrap());
    }
    let taken = vec![2; 20];
    let scale = t.config().reward.scale as f32;
    let dim = t.logic.state_dim();
    let metres = t.config().state.distance_scale as f32;
    let stored = |t: &Trainer| -> Vec<(f32, u8, f32)> {
        let s = t.agent().replay().store();
        // (reward, terminal, goal distance of s' in metres: D_g is the state's second-last entry)
        (0..s.len()).map(|i| (s.rewards[i], s.terminals[i], s.next_states[(i + 1) * dim - 2] * metres)).collect()
    };
    t.store_hindsight(&trace, &taken, Outcome::Goal).unwrap();
    assert!(t.agent().replay().is_empty(), "a goal is not relabelled");
    // Timeout: the goal is the last position, 0.6 m ahead; within c_d = 0.2 m
    // after 14 steps of 0.03 m.
    t.store_hindsight(&trace, &taken, Outcome::Timeout).unwrap();
    let r = stored(&t);
    assert_eq!(r.len(), 14, "{r:?}");
    assert!(r[..13].iter().all(|&(rw, term, _)| rw == scale * 1.0 && term == 0), "heading +C, goal ahead: {r:?}");
    let goal = t.config().reward.goal as f32;
    assert_eq!(r[13].0, scale * (goal + 1.0), "r_goal + C");
    assert_eq!(r[13].1, 1);
    assert!((r[13].2 - 0.18).abs() < 1e-3, "s' is 0.18 m from the new goal: {}", r[13].2);
    assert_eq!(t.agent().counters().env_steps, 0, "relabelled steps are not environment steps");
    // Collision: the goal is 10 steps before the end, 0.3 m ahead: 4 steps.
    t.store_hindsight(&trace, &taken, Outcome::Collision).unwrap();
    assert_eq!(stored(&t).len(), 14 + 4);
    // An episode that ends where it started (within c_d) adds nothing.
    t.store_hindsight(&trace[..6], &taken[..5], Outcome::Timeout).unwrap();
    assert_eq!(stored(&t).len(), 18);
}

/// With `hindsight_after_misses`, a run is the run without hindsight,
/// episode for episode and bit for bit, until that many episodes in a row
/// have missed the goal: the rescue leaves runs that find the goal sooner
/// as they are.
#[test]
fn hindsight_after_misses_leaves_the_run_alone_until_then() {
    let plain = small_cfg(Algorithm::ProDueling);
    let mut rescue = plain.clone();
    rescue.trainer.hindsight_until_goals = Some(1);
    rescue.trainer.hindsight_after_misses = 3;
    let mut a = Trainer::new(plain, small_task()).unwrap();
    let mut b = Trainer::new(rescue, small_task()).unwrap();
    a.run(&mut small_env(), 3, &mut |_| Ok(()), None).unwrap();
    b.run(&mut small_env(), 3, &mut |_| Ok(()), None).unwrap();
    assert!(a.records().iter().all(|r| r.outcome != Outcome::Goal));
    assert_eq!(strip(a.records()), strip(b.records()));
    assert_same_agent(a.agent(), b.agent());
    // The 4th episode follows 3 misses: relabelled from then on.
    a.run(&mut small_env(), 4, &mut |_| Ok(()), None).unwrap();
    b.run(&mut small_env(), 4, &mut |_| Ok(()), None).unwrap();
    assert_eq!(a.agent().counters(), b.agent().counters());
    assert!(b.agent().replay().len() > a.agent().replay().len(), "the 4th missed episode stored twice");
}

/// With `hindsight_after_timeouts`, the rescue starts after that many
/// timeouts in a row, before `hindsight_after_misses` misses, and until
/// then the run is the run without the streak rule, bit for bit. In an
/// empty 8 m arena 1.8 m of driving (60 steps of 0.2 s at 0.15 m/s)
/// reaches neither the goal 2.8 m away nor a wall 3 m away: every episode
/// times out.
#[test]
fn hindsight_after_timeouts_starts_the_rescue_on_a_streak_only() {
    let mut misses = small_cfg(Algorithm::ProDueling);
    misses.trainer.hindsight_until_goals = Some(1);
    misses.trainer.hindsight_after_misses = 100;
    let mut streak = misses.clone();
    streak.trainer.hindsight_after_timeouts = Some(2);
    let open = || KinematicEnv::new(8.0, vec![]);
    let mut a = Trainer::new(misses.clone(), small_task()).unwrap();
    let mut b = Trainer::new(streak.clone(), small_task()).unwrap();
    a.run(&mut open(), 2, &mut |_| Ok(()), None).unwrap();
    b.run(&mut open(), 2, &mut |_| Ok(()), None).unwrap();
    assert!(a.records().iter().all(|r| r.outcome == Outcome::Timeout), "{:?}", strip(a.records()));
    assert_eq!(strip(a.records()), strip(b.records()));
    assert_same_agent(a.agent(), b.agent());
    // The 3rd episode follows 2 timeouts in a row: relabelled, long before 100 misses.
    a.run(&mut open(), 3, &mut |_| Ok(()), None).unwrap();
    b.run(&mut open(), 3, &mut |_| Ok(()), None).unwrap();
    assert!(b.agent().replay().len() > a.agent().replay().len(), "the 3rd timeout stored twice");
    streak.trainer.hindsight_after_timeouts = Some(0);
    let e = Trainer::new(streak, small_task()).unwrap_err().to_string();
    assert!(e.contains("trainer.hindsight_after_timeouts") && e.contains("must be > 0"), "{e}");
}

/// Each record says where its episode ended and how many actions came
/// after its last random one: with epsilon 1 the last action is always
/// random (0), with epsilon 0 none is (`None`), and in between the count
/// never exceeds the episode's steps.
#[test]
fn records_say_where_an_episode_ended_and_how_long_after_a_random_action() {
    let run = |epsilon: f64| {
        let mut cfg = small_cfg(Algorithm::ProDueling);
        cfg.agent.exploration.start = epsilon;
        cfg.agent.exploration.end = epsilon;
        cfg.trainer.eval_every = 0; // no greedy run after the last episode moves the robot
        let mut tr = Trainer::new(cfg, small_task()).unwrap();
        let mut env = small_env();
        tr.run(&mut env, 6, &mut |_| Ok(()), None).unwrap();
        (tr.records().to_vec(), env.pose)
    };
    let (all_random, last_pose) = run(1.0);
    assert!(all_random.iter().all(|r| r.steps_since_random == Some(0)), "{all_random:?}");
    assert_eq!(all_random.last().unwrap().end_pose, Some(last_pose), "the last episode ended where the robot is");
    assert!(all_random.iter().all(|r| r.end_pose.is_some()));
    let (greedy, _) = run(0.0);
    assert!(greedy.iter().all(|r| r.steps_since_random.is_none()), "{greedy:?}");
    let (half, _) = run(0.5);
    for r in &half {
        let k = r.steps_since_random.expect("60-step episodes at epsilon 0.5 have a random action");
        assert!(k < r.steps, "{r:?}");
    }
    assert!(half.iter().any(|r| r.steps_since_random > Some(0)), "{half:?}");
}
