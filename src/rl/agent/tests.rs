//! Tests of the agent: variants, learning steps, n-step returns, target
//! updates, exploration and its holds.

use super::*;
use crate::rl::schedule::DecayUnit;

#[test]
fn algorithm_names_round_trip_and_match_serde() {
    for a in Algorithm::ALL {
        assert_eq!(a.as_str().parse::<Algorithm>(), Ok(a));
        assert_eq!(serde_yaml_ng::from_str::<Algorithm>(a.as_str()).unwrap(), a);
    }
    let e = "ddqn".parse::<Algorithm>().unwrap_err();
    assert_eq!(e, "'ddqn' is not one of pro_dueling, dqn, dueling, per");
}

fn small(algorithm: Algorithm) -> AgentConfig {
    AgentConfig {
        algorithm,
        hidden: [16, 16],
        batch_size: 8,
        learning_starts: 8,
        target_update_every: 5,
        ..Default::default()
    }
}

#[test]
fn variants_by_config() {
    for (alg, dueling, per) in [
        (Algorithm::Dqn, false, false),
        (Algorithm::ProDueling, true, true),
        (Algorithm::Dueling, true, false),
        (Algorithm::Per, false, true),
    ] {
        let a = Agent::new(small(alg), 14, 5).unwrap();
        assert_eq!(matches!(a.shape().head, Head::Dueling(_)), dueling);
        assert_eq!(matches!(a.replay(), Replay::Prioritized(_)), per);
    }
    assert_eq!(Algorithm::Dqn.default_reward(), RewardKind::Sparse);
    assert_eq!(Algorithm::ProDueling.default_reward(), RewardKind::Paper);
}

#[test]
fn exploratory_actions_are_held_and_an_episode_end_lets_go() {
    use crate::rl::schedule::EpsilonSchedule;
    let explore_always = EpsilonSchedule { start: 1.0, end: 1.0, decay: 1.0, ..Default::default() };
    let runs_of = |hold_max: Option<u32>| {
        let cfg = AgentConfig { exploration: EpsilonSchedule { hold_max, ..explore_always.clone() }, ..small(Algorithm::ProDueling) };
        let mut a = Agent::new(cfg, 3, 5).unwrap();
        let acts: Vec<usize> = (0..2000).map(|_| a.act(&[0.0; 3]).unwrap()).collect();
        // Runs of equal actions; with 5 actions, plain epsilon-greedy repeats one
        // a fifth of the time.
        let repeats = acts.windows(2).filter(|w| w[0] == w[1]).count() as f64 / 1999.0;
        (a, repeats)
    };
    let (_, plain) = runs_of(None);
    assert!((plain - 0.2).abs() < 0.04, "plain epsilon-greedy repeats {plain}");
    let (mut held, repeats) = runs_of(Some(50));
    // Mean hold 2.77 steps: about 64 % of the steps continue a hold, plus the
    // fifth of the rest that repeat by chance.
    assert!(repeats > 0.6, "held exploration repeats {repeats}");
    // An episode's end ends the hold: the next action is a fresh draw.
    held.held = Some((4, 10));
    held.end_episode().unwrap();
    assert_eq!(held.held, None);
    held.held = Some((4, 10));
    held.abandon_episode();
    assert_eq!(held.held, None);
}

#[test]
fn a_temperature_draws_exploratory_actions_by_their_values() {
    use crate::rl::schedule::EpsilonSchedule;
    let explore_always = EpsilonSchedule { start: 1.0, end: 1.0, decay: 1.0, ..Default::default() };
    let after = AfterConvergence { temperature: Some(1.0), ..Default::default() };
    let cfg = AgentConfig { exploration: explore_always.clone(), after_convergence: Some(after), ..small(Algorithm::ProDueling) };
    let state = [0.3, -0.8, 0.5];
    let mut a = Agent::new(cfg.clone(), 3, 5).unwrap();
    let q: Vec<f64> = a.q_values(&state).unwrap().iter().map(|&v| v as f64).collect();
    let spread = q.iter().cloned().fold(f64::MIN, f64::max) - q.iter().cloned().fold(f64::MAX, f64::min);
    assert!(spread > 1e-3, "an untrained network still tells its actions apart: {q:?}");
    // A temperature of a third of the spread: the best action is drawn
    // e^3 = 20 times as often as the worst.
    let t = spread / 3.0;
    a.cfg.after_convergence = Some(AfterConvergence { temperature: Some(t), ..after });
    let shares = |a: &mut Agent| {
        let mut n = [0usize; 5];
        for _ in 0..20_000 {
            n[a.act(&state).unwrap()] += 1;
            assert!(a.last_action_random());
        }
        n.map(|k| k as f64 / 20_000.0)
    };
    for share in shares(&mut a) {
        assert!((share - 0.2).abs() < 0.015, "uniform before the switch: {share}");
    }
    a.set_switched(true);
    let total: f64 = q.iter().map(|v| (v / t).exp()).sum();
    for (share, v) in shares(&mut a).iter().zip(&q) {
        let expected = (v / t).exp() / total;
        assert!((share - expected).abs() < 0.015, "share {share}, Boltzmann {expected}");
    }
    // The same temperature for the whole run (exploration.temperature).
    let whole = EpsilonSchedule { temperature: Some(t), ..explore_always };
    let mut b = Agent::new(AgentConfig { exploration: whole.clone(), after_convergence: None, ..cfg.clone() }, 3, 5).unwrap();
    let best = argmax(b.q_values(&state).unwrap());
    let worst = q.iter().enumerate().min_by(|x, y| x.1.total_cmp(y.1)).unwrap().0;
    let s = shares(&mut b);
    assert!(s[best] > 10.0 * s[worst], "{s:?}");
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let cfg = AgentConfig { exploration: EpsilonSchedule { temperature: Some(bad), ..whole.clone() }, ..cfg.clone() };
        let e = Agent::new(cfg, 3, 5).unwrap_err();
        assert!(e.to_string().contains("exploration.temperature"), "{e}");
    }
}

#[test]
fn learning_waits_for_buffer_and_syncs_target() {
    let mut a = Agent::new(small(Algorithm::ProDueling), 3, 2).unwrap();
    let s = [0.1f32, 0.2, 0.3];
    for k in 0..7 {
        a.observe(&s, k % 2, 1.0, &s, false).unwrap();
        assert!(a.learn().unwrap().is_none());
    }
    a.observe(&s, 0, 1.0, &s, true).unwrap();
    assert!(a.learn().unwrap().is_some());
    assert_ne!(a.online().params(), a.target().params());
    for _ in 0..4 {
        a.observe(&s, 0, 1.0, &s, false).unwrap();
        a.learn().unwrap();
    }
    assert_eq!(a.counters().learn_steps, 5);
    assert_eq!(a.online().params(), a.target().params());
}

/// `gradient_steps: k` takes k gradient steps per learning step, each
/// counted (target period, beta) as one learning step.
#[test]
fn gradient_steps_count_as_learning_steps() {
    let s = [0.1f32, 0.2, 0.3];
    let filled = |k: u32| {
        let mut a = Agent::new(AgentConfig { gradient_steps: k, ..small(Algorithm::ProDueling) }, 3, 2).unwrap();
        for i in 0..8 {
            a.observe(&s, i % 2, 1.0, &s, i == 7).unwrap();
        }
        a
    };
    // Target copy every 5 learning steps (small()): 5 gradient steps in
    // one learning step end on a copy, 3 do not.
    let mut five = filled(5);
    let beta0 = five.beta();
    let stats = five.learn().unwrap().expect("due");
    assert!(stats.loss.is_finite() && stats.grad_norm > 0.0);
    assert_eq!(five.counters().learn_steps, 5);
    assert!(five.beta() > beta0);
    assert_eq!(five.online().params(), five.target().params());
    let mut three = filled(3);
    three.learn().unwrap().expect("due");
    assert_eq!(three.counters().learn_steps, 3);
    assert_ne!(three.online().params(), three.target().params());
    // One gradient step is not three: the networks differ.
    let mut one = filled(1);
    one.learn().unwrap().expect("due");
    assert_ne!(one.online().params(), three.online().params());
    for bad in [0, MAX_GRADIENT_STEPS + 1] {
        assert!(Agent::new(AgentConfig { gradient_steps: bad, ..Default::default() }, 3, 2).is_err(), "k {bad}");
    }
}

/// Stored transitions in slot order: (state[0], action, reward, next[0], terminal, horizon).
fn stored(a: &Agent) -> Vec<(f32, u8, f32, f32, u8, u8)> {
    let st = a.replay().store();
    (0..st.len())
        .map(|i| (st.states[i * st.dim()], st.actions[i], st.rewards[i], st.next_states[i * st.dim()], st.terminals[i], st.horizons[i]))
        .collect()
}

#[test]
fn n_step_returns_sum_discounted_rewards_and_shorten_at_the_end() {
    let cfg = AgentConfig { n_step: 3, gamma: 0.5, ..small(Algorithm::ProDueling) };
    let mut a = Agent::new(cfg, 1, 2).unwrap();
    // A timeout after 5 steps: states 0..=5, rewards 1..=5.
    for k in 0..5 {
        a.observe(&[k as f32], k % 2, (k + 1) as f32, &[(k + 1) as f32], false).unwrap();
        assert_eq!(a.replay().len(), k.saturating_sub(1), "a step waits for its n-step return");
    }
    a.end_episode().unwrap();
    assert_eq!(
        stored(&a),
        vec![
            (0.0, 0, 1.0 + 0.5 * 2.0 + 0.25 * 3.0, 3.0, 0, 3),
            (1.0, 1, 2.0 + 0.5 * 3.0 + 0.25 * 4.0, 4.0, 0, 3),
            (2.0, 0, 3.0 + 0.5 * 4.0 + 0.25 * 5.0, 5.0, 0, 3),
            // Cut off by the timeout: shorter, bootstrapped from the last state.
            (3.0, 1, 4.0 + 0.5 * 5.0, 5.0, 0, 2),
            (4.0, 0, 5.0, 5.0, 0, 1),
        ]
    );
    assert_eq!(a.counters().env_steps, 5);
    // A collision at the third step: every pending step is terminal.
    let mut b = Agent::new(AgentConfig { n_step: 3, gamma: 0.5, ..small(Algorithm::Dqn) }, 1, 2).unwrap();
    b.observe(&[0.0], 0, 1.0, &[1.0], false).unwrap();
    b.observe(&[1.0], 0, 2.0, &[2.0], false).unwrap();
    b.observe(&[2.0], 1, -4.0, &[3.0], true).unwrap();
    b.end_episode().unwrap();
    assert_eq!(
        stored(&b),
        vec![
            (0.0, 0, 1.0 + 0.5 * 2.0 - 0.25 * 4.0, 3.0, 1, 3),
            (1.0, 0, 2.0 - 0.5 * 4.0, 3.0, 1, 2),
            (2.0, 1, -4.0, 3.0, 1, 1),
        ]
    );
    // A given-up episode leaves nothing behind for the next one.
    b.observe(&[7.0], 0, 1.0, &[8.0], false).unwrap();
    b.abandon_episode();
    b.end_episode().unwrap();
    assert_eq!(b.replay().len(), 3);
}

#[test]
fn n_step_cut_stops_returns_before_an_exploratory_action() {
    let cfg = AgentConfig { n_step: 3, gamma: 0.5, n_step_cut: NStepCut::Exploratory, ..small(Algorithm::ProDueling) };
    let mut a = Agent::new(cfg.clone(), 1, 2).unwrap();
    // Five steps with rewards 1..=5 and a timeout; the action of step 2 is
    // not the greedy one, every other is.
    let actions: Vec<usize> = (0..5)
        .map(|k| {
            let g = a.greedy(&[k as f32]).unwrap();
            if k == 2 { 1 - g } else { g }
        })
        .collect();
    for (k, &act) in actions.iter().enumerate() {
        a.observe(&[k as f32], act, (k + 1) as f32, &[(k + 1) as f32], false).unwrap();
    }
    a.end_episode().unwrap();
    let (a0, a1, a2, a3, a4) = (actions[0] as u8, actions[1] as u8, actions[2] as u8, actions[3] as u8, actions[4] as u8);
    assert_eq!(
        stored(&a),
        vec![
            // Steps 0 and 1 stop at state 2, before the exploratory action.
            (0.0, a0, 1.0 + 0.5 * 2.0, 2.0, 0, 2),
            (1.0, a1, 2.0, 2.0, 0, 1),
            // The exploratory step's own return is a full one.
            (2.0, a2, 3.0 + 0.5 * 4.0 + 0.25 * 5.0, 5.0, 0, 3),
            (3.0, a3, 4.0 + 0.5 * 5.0, 5.0, 0, 2),
            (4.0, a4, 5.0, 5.0, 0, 1),
        ]
    );
    // Without the cut the same steps give full returns.
    let mut b = Agent::new(AgentConfig { n_step_cut: NStepCut::Never, ..cfg.clone() }, 1, 2).unwrap();
    for (k, &act) in actions.iter().enumerate() {
        b.observe(&[k as f32], act, (k + 1) as f32, &[(k + 1) as f32], false).unwrap();
    }
    b.end_episode().unwrap();
    assert_eq!(stored(&b)[0], (0.0, a0, 1.0 + 0.5 * 2.0 + 0.25 * 3.0, 3.0, 0, 3));
    // after_convergence.n_step_cut: full returns before the switch, cut after it.
    let after = AfterConvergence { n_step_cut: Some(NStepCut::Exploratory), ..Default::default() };
    let mut c = Agent::new(AgentConfig { n_step_cut: NStepCut::Never, after_convergence: Some(after), ..cfg }, 1, 2).unwrap();
    for switched in [false, true] {
        c.set_switched(switched);
        for (k, &act) in actions.iter().enumerate() {
            c.observe(&[k as f32], act, (k + 1) as f32, &[(k + 1) as f32], false).unwrap();
        }
        c.end_episode().unwrap();
    }
    let horizons: Vec<u8> = stored(&c).iter().map(|t| t.5).collect();
    assert_eq!(horizons, [3, 3, 3, 2, 1, 2, 1, 3, 2, 1]);
    assert_eq!(serde_yaml_ng::from_str::<NStepCut>("exploratory").unwrap(), NStepCut::Exploratory);
    assert_eq!(AgentConfig::default().n_step_cut, NStepCut::Never);
}

#[test]
fn one_step_is_n_step_one() {
    let mut a = Agent::new(small(Algorithm::Dqn), 1, 2).unwrap();
    a.observe(&[0.0], 1, 2.0, &[1.0], false).unwrap();
    a.end_episode().unwrap();
    assert_eq!(stored(&a), vec![(0.0, 1, 2.0, 1.0, 0, 1)]);
}

/// An agent with a moving average of weight 0.25 after one learning step,
/// checked to have moved a quarter of the way to the online network, and
/// the state it learnt on.
fn one_averaged_step(cfg: AgentConfig) -> (Agent, [f32; 3]) {
    let mut a = Agent::new(cfg, 3, 2).unwrap();
    assert_eq!(a.evaluated().params(), a.online().params(), "the average starts as the online network");
    let s = [0.1f32, 0.2, 0.3];
    for k in 0..8 {
        a.observe(&s, k % 2, 1.0, &s, false).unwrap();
    }
    let before = a.evaluated().params().to_vec();
    a.learn().unwrap().unwrap();
    let (online, average) = (a.online().params(), a.evaluated().params());
    for i in 0..before.len() {
        let want = before[i] + 0.25 * (online[i] - before[i]);
        assert!((average[i] - want).abs() <= 1e-6 * (1.0 + want.abs()), "param {i}: {} vs {want}", average[i]);
    }
    assert_ne!(online, average);
    (a, s)
}

/// Q-values of one state under `net`.
fn q_of(net: &QNetwork, s: &[f32]) -> Vec<f32> {
    let mut q = vec![0.0; net.shape().actions];
    net.q_single(s, &mut SingleScratch::new(net.shape()), &mut q);
    q
}

#[test]
fn an_averaged_network_acts_and_follows_the_online_one_part_way() {
    let (mut a, s) = one_averaged_step(AgentConfig { act_average: Some(0.25), ..small(Algorithm::ProDueling) });
    let (online, acting) = (a.online().params().to_vec(), a.acting().params().to_vec());
    // Greedy actions and Q-values are the average's, not the online network's.
    let (q_avg, q_online) = (q_of(a.acting(), &s), q_of(a.online(), &s));
    assert_ne!(q_avg, q_online);
    assert_eq!(a.q_values(&s).unwrap(), &q_avg[..]);
    assert_eq!(a.evaluated().params(), &acting[..], "the average is also what is evaluated");
    // The evaluated slot swaps in and out (the trainer's kept network).
    let mut other = QNetwork::from_params(*a.shape(), vec![0.5; online.len()]).unwrap();
    a.swap_evaluated(&mut other);
    assert!(a.acting().params().iter().all(|&p| p == 0.5));
    assert_eq!(a.online().params(), &online[..], "the online network stays");
    a.swap_evaluated(&mut other);
    assert_eq!(a.acting().params(), &acting[..]);
    // Without the option the online network acts.
    let plain = Agent::new(small(Algorithm::ProDueling), 3, 2).unwrap();
    assert!(std::ptr::eq(plain.acting(), plain.online()));
    for bad in [0.0, 1.5, -0.1, f64::NAN] {
        let e = Agent::new(AgentConfig { act_average: Some(bad), ..Default::default() }, 3, 2).unwrap_err();
        assert!(e.to_string().contains("agent.act_average"), "{e}");
        let e = Agent::new(AgentConfig { eval_average: Some(bad), ..Default::default() }, 3, 2).unwrap_err();
        assert!(e.to_string().contains("agent.eval_average"), "{e}");
    }
    let both = AgentConfig { act_average: Some(0.1), eval_average: Some(0.1), ..Default::default() };
    assert!(Agent::new(both, 3, 2).unwrap_err().to_string().contains("cannot go with agent.act_average"));
}

#[test]
fn an_evaluated_average_leaves_the_acting_network_online() {
    let (mut a, s) = one_averaged_step(AgentConfig { eval_average: Some(0.25), ..small(Algorithm::ProDueling) });
    assert!(std::ptr::eq(a.acting(), a.online()), "training acts with the online network");
    let (q_avg, q_online) = (q_of(a.evaluated(), &s), q_of(a.online(), &s));
    assert_ne!(q_avg, q_online);
    assert_eq!(a.q_values(&s).unwrap(), &q_online[..]);
    assert_eq!(a.greedy(&s).unwrap(), argmax(&q_online));
    assert_eq!(a.greedy_evaluated(&s).unwrap(), argmax(&q_avg));
}

#[test]
fn soft_target_updates_move_part_way() {
    let cfg = AgentConfig { target_tau: 0.25, target_update_every: 1, ..small(Algorithm::Dqn) };
    let mut a = Agent::new(cfg, 3, 2).unwrap();
    let s = [0.1f32, 0.2, 0.3];
    for k in 0..8 {
        a.observe(&s, k % 2, 1.0, &s, false).unwrap();
    }
    let before = a.target().params().to_vec();
    a.learn().unwrap().unwrap();
    let (online, target) = (a.online().params(), a.target().params());
    for i in 0..before.len() {
        let want = before[i] + 0.25 * (online[i] - before[i]);
        assert!((target[i] - want).abs() <= 1e-6 * (1.0 + want.abs()), "param {i}: {} vs {want}", target[i]);
    }
    assert_ne!(online, target);
    for bad in [0.0, 1.5, f64::NAN] {
        assert!(Agent::new(AgentConfig { target_tau: bad, ..Default::default() }, 3, 2).is_err(), "tau {bad}");
    }
    for bad in [0, MAX_N_STEP + 1] {
        assert!(Agent::new(AgentConfig { n_step: bad, ..Default::default() }, 3, 2).is_err(), "n {bad}");
    }
}

#[test]
fn bad_inputs_are_errors() {
    let mut a = Agent::new(small(Algorithm::Dqn), 3, 2).unwrap();
    assert!(matches!(a.act(&[0.0; 4]), Err(RlError::Dimension { .. })));
    assert!(matches!(a.observe(&[0.0; 3], 2, 0.0, &[0.0; 3], false), Err(RlError::Action { .. })));
    assert!(a.observe(&[0.0; 3], 1, f32::NAN, &[0.0; 3], false).is_err());
    let bad = AgentConfig { gamma: 1.5, ..Default::default() };
    assert!(matches!(Agent::new(bad, 3, 2), Err(RlError::Config { .. })));
}

#[test]
fn same_seed_same_behaviour() {
    let run = || {
        let mut a = Agent::new(small(Algorithm::ProDueling), 3, 4).unwrap();
        let mut acts = vec![];
        for k in 0..60 {
            let s = [(k as f32 * 0.3).sin(), (k as f32 * 0.7).cos(), 0.5];
            let act = a.act(&s).unwrap();
            acts.push(act);
            a.observe(&s, act, (act as f32) - 1.0, &s, k % 10 == 9).unwrap();
            a.learn().unwrap();
            if k % 10 == 9 {
                a.end_episode().unwrap();
            }
        }
        (acts, a.online().params().to_vec())
    };
    assert_eq!(run(), run());
}

/// A 10-state chain: actions 0 = left, 1 = right; reaching state 9 ends
/// the episode with +10, every other step costs -1; start states are
/// drawn uniformly from 0..=8 by the environment's own RNG; 30-step limit
/// (truncation). The optimal policy is "right" everywhere.
fn learns_chain(algorithm: Algorithm) {
    let cfg = AgentConfig {
        algorithm,
        seed: 7,
        hidden: [32, 32],
        optimizer: AdamConfig { learning_rate: 1e-3, ..Default::default() },
        gamma: 0.9,
        batch_size: 32,
        learning_starts: 64,
        target_update_every: 50,
        replay: ReplayConfig { capacity: 2000, beta_steps: 3000, ..Default::default() },
        exploration: EpsilonSchedule {
            kind: super::super::schedule::DecayKind::Linear,
            unit: super::super::schedule::DecayUnit::Step,
            start: 1.0,
            end: 0.05,
            duration: 2000,
            ..Default::default()
        },
        ..Default::default()
    };
    let mut agent = Agent::new(cfg, 10, 2).unwrap();
    let mut env_rng = ChaCha8Rng::seed_from_u64(99);
    let one_hot = |s: usize| {
        let mut v = [0.0f32; 10];
        v[s] = 1.0;
        v
    };
    let budget = 4000; // environment steps
    while agent.counters().env_steps < budget {
        let mut s = env_rng.gen_range(0..9);
        for _ in 0..30 {
            let a = agent.act(&one_hot(s)).unwrap();
            let s2 = if a == 1 { s + 1 } else { s.saturating_sub(1) };
            let done = s2 == 9;
            let r = if done { 10.0 } else { -1.0 };
            agent.observe(&one_hot(s), a, r, &one_hot(s2), done).unwrap();
            agent.learn().unwrap();
            s = s2;
            if done {
                break;
            }
        }
        agent.end_episode().unwrap();
    }
    for s in 0..9 {
        assert_eq!(agent.greedy(&one_hot(s)).unwrap(), 1, "{algorithm:?}: state {s}, Q = {:?}", agent.q_values(&one_hot(s)).unwrap());
    }
}

#[test]
fn dqn_learns_chain() {
    learns_chain(Algorithm::Dqn);
}

#[test]
fn pro_dueling_learns_chain() {
    learns_chain(Algorithm::ProDueling);
}

/// `after_convergence` changes the n-step horizon and the target period
/// from the episode after the switch on, and nothing before it.
#[test]
fn after_convergence_switches_horizon_and_target_period() {
    let after = AfterConvergence { n_step: Some(4), target_update_every: Some(3), learning_rate: Some(5e-5), gradient_steps: Some(2), epsilon_end: Some(0.01), from_goals: None, n_step_cut: None, double_dqn: Some(true), temperature: None };
    let exploration = EpsilonSchedule { unit: DecayUnit::Step, decay: 0.5, ..Default::default() };
    let cfg = AgentConfig {
        n_step: 2,
        gamma: 0.5,
        target_update_every: 100,
        exploration,
        after_convergence: Some(after),
        ..small(Algorithm::ProDueling)
    };
    let mut a = Agent::new(cfg.clone(), 1, 2).unwrap();
    let episode = |a: &mut Agent, from: usize| {
        for k in from..from + 6 {
            a.observe(&[k as f32], 0, 1.0, &[(k + 1) as f32], false).unwrap();
        }
        a.end_episode().unwrap();
    };
    episode(&mut a, 0);
    assert!(stored(&a).iter().all(|t| t.5 <= 2), "before: 2-step returns");
    assert_eq!(a.learner.adam.config().learning_rate, 1e-4);
    assert!(!a.learner.double_dqn());
    assert_eq!(a.epsilon(), 0.05, "0.5^6 is below exploration.end");
    a.set_switched(true);
    assert_eq!(a.learner.adam.config().learning_rate, 5e-5);
    assert!(a.learner.double_dqn(), "after_convergence.double_dqn");
    assert_eq!(a.epsilon(), 0.5f64.powi(6), "the schedule goes on decaying to the new floor");
    episode(&mut a, 10);
    assert_eq!(a.epsilon(), 0.01);
    let horizons: Vec<u8> = stored(&a)[6..].iter().map(|t| t.5).collect();
    assert_eq!(horizons, [4, 4, 4, 3, 2, 1], "after: 4-step returns, shorter at the timeout");
    // Target copies every 3 learning steps now (100 before).
    let mut synced = Vec::new();
    for _ in 0..6 {
        a.learn().unwrap();
        synced.push(a.online().params() == a.target().params());
    }
    // Two gradient steps per learning step: copies at 3, 6, 9 and 12, so
    // online and target are equal after learning steps 3 (6) and 6 (12).
    assert_eq!(synced, [false, false, true, false, false, true]);
    assert_eq!(a.counters().learn_steps, 12);
    // Without after_convergence the switch changes nothing.
    let mut plain = Agent::new(AgentConfig { after_convergence: None, ..cfg.clone() }, 1, 2).unwrap();
    plain.set_switched(true);
    episode(&mut plain, 0);
    assert!(stored(&plain).iter().all(|t| t.5 <= 2));
    for (bad, field) in [
        (AfterConvergence { n_step: Some(0), ..after }, "agent.after_convergence.n_step"),
        (AfterConvergence { target_update_every: Some(0), ..after }, "agent.after_convergence.target_update_every"),
        (AfterConvergence { learning_rate: Some(f64::NAN), ..after }, "agent.after_convergence.learning_rate"),
        (AfterConvergence { epsilon_end: Some(1.5), ..after }, "agent.after_convergence.epsilon_end"),
        (AfterConvergence { gradient_steps: Some(0), ..after }, "agent.after_convergence.gradient_steps"),
        (AfterConvergence { from_goals: Some(0), ..after }, "agent.after_convergence.from_goals"),
        (AfterConvergence { temperature: Some(0.0), ..after }, "agent.after_convergence.temperature"),
    ] {
        let e = Agent::new(AgentConfig { after_convergence: Some(bad), ..cfg.clone() }, 1, 2).unwrap_err();
        assert!(e.to_string().contains(field), "{e}");
    }
    assert_eq!(cfg.max_n_step(), 4);
}
