//! The trainer's goal-count switches: holds, epsilon's late floor, the late
//! heading term, `agent.after_convergence` and the hindsight rescue, each
//! taking over or ending at the goal count it names.

use super::*;

/// Holds apply from `hold_from_goals` goals until `hold_until_goals` goals;
/// before they begin, a run is the run without holds, draw for draw.
#[test]
fn holds_run_between_the_goals_asked_for() {
    let mut cfg = small_cfg(Algorithm::ProDueling);
    cfg.agent.exploration.hold_max = Some(50);
    // Holds allowed after each of 0, 1, 2 goals, for each (from, until).
    let allowed = |cfg: &RlConfig| -> Vec<bool> {
        let mut t = Trainer::new(cfg.clone(), small_task()).unwrap();
        let mut seen = Vec::new();
        for goals in 0..3 {
            t.run(&mut small_env(), goals + 1, &mut |_| Ok(()), None).unwrap();
            seen.push(t.agent.holds_allowed());
            t.records[goals as usize].outcome = Outcome::Goal; // as if this episode had reached the goal
        }
        seen
    };
    for (from, until, want) in [
        (None, Some(1), [true, false, false]),
        (None, None, [true, true, true]),
        (Some(1), Some(2), [false, true, false]),
        (Some(1), None, [false, true, true]),
    ] {
        (cfg.agent.exploration.hold_from_goals, cfg.agent.exploration.hold_until_goals) = (from, until);
        assert_eq!(allowed(&cfg), want, "hold_from_goals {from:?}, hold_until_goals {until:?}");
    }
    let run = |cfg: &RlConfig| {
        let mut t = Trainer::new(cfg.clone(), small_task()).unwrap();
        t.run(&mut small_env(), 3, &mut |_| Ok(()), None).unwrap();
        assert!(t.records().iter().all(|r| r.outcome != Outcome::Goal), "the small task takes longer to learn");
        t.records().iter().map(|r| (r.steps, r.total_reward.to_bits())).collect::<Vec<_>>()
    };
    let before_the_first_goal = run(&cfg);
    cfg.agent.exploration.hold_max = None;
    assert_eq!(before_the_first_goal, run(&cfg), "holds from the first goal: no goal yet, the run without holds");
    cfg.agent.exploration.hold_max = Some(50);
    cfg.agent.exploration.hold_from_goals = None;
    assert_ne!(before_the_first_goal, run(&cfg), "holds from the start change the run");
    for (from, until) in [(Some(0), None), (Some(2), Some(2))] {
        (cfg.agent.exploration.hold_from_goals, cfg.agent.exploration.hold_until_goals) = (from, until);
        assert!(Trainer::new(cfg.clone(), small_task()).unwrap_err().to_string().contains("exploration.hold_from_goals"));
    }
}

/// `exploration.late_end` and `reward.late_heading` take over in the episode
/// after the goal they name, each on its own count.
#[test]
fn late_switches_take_over_at_their_goals() {
    let mut cfg = small_cfg(Algorithm::ProDueling);
    cfg.agent.exploration.start = 0.0; // epsilon sits on its floor from the start
    cfg.agent.exploration.late_end = Some(0.02);
    cfg.agent.exploration.late_end_from_goals = Some(2);
    let after = crate::rl::AfterConvergence { epsilon_end: Some(0.1), from_goals: Some(1), ..Default::default() };
    cfg.agent.after_convergence = Some(after);
    (cfg.reward.goal, cfg.reward.collision) = (0.0, 0.0); // returns are the heading term alone
    (cfg.reward.late_heading, cfg.reward.late_heading_from_goals) = (Some(0.0), Some(3));
    let mut t = Trainer::new(cfg, small_task()).unwrap();
    let mut headings = Vec::new();
    for episodes in 1..=4 {
        t.run(&mut small_env(), episodes, &mut |_| Ok(()), None).unwrap();
        headings.push(t.logic.heading());
        t.records[episodes as usize - 1].outcome = Outcome::Goal; // as if it had reached the goal
    }
    let floors: Vec<f64> = t.records().iter().map(|r| r.epsilon).collect();
    assert_eq!(floors, [0.05, 0.1, 0.02, 0.02], "exploration.end, then after_convergence's, then late_end");
    assert_eq!(headings, [1.0, 1.0, 1.0, 0.0], "C, then late_heading from the episode after the 3rd goal");
    assert!(t.records[..3].iter().any(|r| r.total_reward != 0.0), "C = 1 is paid before the switch");
    assert_eq!(t.records[3].total_reward, 0.0, "and nothing after it");
}

/// `after_convergence.from_goals`: the switch comes at the start of the
/// episode after the k-th goal of the run, converged or not.
#[test]
fn after_convergence_can_switch_at_a_goal_count() {
    let mut cfg = small_cfg(Algorithm::ProDueling);
    cfg.agent.after_convergence =
        Some(crate::rl::AfterConvergence { n_step: Some(5), from_goals: Some(2), ..Default::default() });
    cfg.trainer.eval_every = 0;
    let mut t = Trainer::new(cfg, small_task()).unwrap();
    t.run(&mut small_env(), 3, &mut |_| Ok(()), None).unwrap();
    for (r, outcome) in t.records.iter_mut().zip([Outcome::Goal, Outcome::Collision, Outcome::Timeout]) {
        r.outcome = outcome;
    }
    t.run(&mut small_env(), 4, &mut |_| Ok(()), None).unwrap();
    assert!(!t.agent.switched(), "one goal before episode 3");
    for r in &mut t.records {
        r.outcome = Outcome::Goal;
    }
    t.run(&mut small_env(), 5, &mut |_| Ok(()), None).unwrap();
    assert!(t.agent.switched(), "four goals before episode 4, not converged by the README's definition");
    assert!(!has_converged(t.records()));
}

#[test]
fn hindsight_ends_after_the_goals_asked_for() {
    let mut cfg = small_cfg(Algorithm::ProDueling);
    cfg.trainer.hindsight_until_goals = Some(1);
    let mut t = Trainer::new(cfg.clone(), small_task()).unwrap();
    t.run(&mut small_env(), 3, &mut |_| Ok(()), None).unwrap();
    assert!(t.records().iter().all(|r| r.outcome != Outcome::Goal), "the small task takes longer to learn");
    let steps = |t: &Trainer| t.records().iter().map(|r| u64::from(r.steps)).sum::<u64>();
    assert_eq!(t.agent().counters().env_steps, steps(&t));
    assert!(t.agent().replay().len() as u64 > steps(&t), "hindsight episodes stored too");
    t.records[0].outcome = Outcome::Goal; // as if episode 0 had reached the goal
    let before = t.agent().replay().len() as u64 - steps(&t);
    t.run(&mut small_env(), 4, &mut |_| Ok(()), None).unwrap();
    assert_eq!(t.agent().replay().len() as u64 - steps(&t), before, "after the first goal: real steps only");
    // Not with geodesic shaping, whose potential is the task goal's.
    cfg.reward.shaping = Shaping::Geodesic;
    let e = Trainer::new(cfg, small_task()).unwrap_err().to_string();
    assert!(e.contains("trainer.hindsight_until_goals") && e.contains("reward.shaping"), "{e}");
}
