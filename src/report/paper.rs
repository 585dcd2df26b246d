//! The numbers the paper reports, for tables and Fig. 16.
//!
//! Source: PAPER.md, section IV ("Analysis and verification"): greedy path
//! steps per world (A: 235 / 283, B: 268 / 298, C: 258 / 311 and 302 / 337),
//! the corridor path lengths (D: 7.835 m / 8.563 m) and the episode after
//! which Pro-Dueling "tends to converge" (about 100, 150 and 380; the paper
//! states no DQN convergence episode and no spread over seeds). Fig. 13 is
//! one figure for "the environments" of C; 380 is listed for mixed1 only.

/// The paper's results for one world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperWorld {
    /// World name as in `config/tasks.yaml`.
    pub world: &'static str,
    /// Training episodes ("rounds").
    pub episodes: u32,
    /// Greedy path steps of Pro-Dueling DQN and of DQN.
    pub pro_dueling_steps: Option<u32>,
    pub dqn_steps: Option<u32>,
    /// Greedy path length in metres (corridor only).
    pub pro_dueling_m: Option<f64>,
    pub dqn_m: Option<f64>,
    /// Episode after which Pro-Dueling "tends to converge" (the paper's
    /// reading of its reward curve, not our convergence definition).
    pub pro_dueling_converges_after: Option<u32>,
}

/// Every world of the paper, in the paper's order.
pub const PAPER_WORLDS: [PaperWorld; 5] = [
    PaperWorld {
        world: "discrete",
        episodes: 200,
        pro_dueling_steps: Some(235),
        dqn_steps: Some(283),
        pro_dueling_m: None,
        dqn_m: None,
        pro_dueling_converges_after: Some(100),
    },
    PaperWorld {
        world: "u_shape",
        episodes: 400,
        pro_dueling_steps: Some(268),
        dqn_steps: Some(298),
        pro_dueling_m: None,
        dqn_m: None,
        pro_dueling_converges_after: Some(150),
    },
    PaperWorld {
        world: "mixed1",
        episodes: 500,
        pro_dueling_steps: Some(258),
        dqn_steps: Some(311),
        pro_dueling_m: None,
        dqn_m: None,
        pro_dueling_converges_after: Some(380),
    },
    PaperWorld {
        world: "mixed2",
        episodes: 500,
        pro_dueling_steps: Some(302),
        dqn_steps: Some(337),
        pro_dueling_m: None,
        dqn_m: None,
        pro_dueling_converges_after: None,
    },
    PaperWorld {
        world: "corridor",
        episodes: 0,
        pro_dueling_steps: None,
        dqn_steps: None,
        pro_dueling_m: Some(7.835),
        dqn_m: Some(8.563),
        pro_dueling_converges_after: None,
    },
];

/// The paper's entry for a world, if it has one.
pub fn paper_world(world: &str) -> Option<&'static PaperWorld> {
    PAPER_WORLDS.iter().find(|w| w.world == world)
}

/// The paper's greedy steps for `algorithm` (`pro_dueling` or `dqn`).
pub fn paper_steps(world: &str, algorithm: &str) -> Option<u32> {
    let w = paper_world(world)?;
    match algorithm {
        "pro_dueling" => w.pro_dueling_steps,
        "dqn" => w.dqn_steps,
        _ => None,
    }
}

/// The paper's greedy path metres for `algorithm`.
pub fn paper_metres(world: &str, algorithm: &str) -> Option<f64> {
    let w = paper_world(world)?;
    match algorithm {
        "pro_dueling" => w.pro_dueling_m,
        "dqn" => w.dqn_m,
        _ => None,
    }
}

/// Display name of an algorithm key.
pub fn algorithm_label(algorithm: &str) -> String {
    match algorithm {
        "pro_dueling" => "Pro-Dueling DQN".into(),
        "dqn" => "DQN".into(),
        "dueling" => "Dueling DQN".into(),
        "per" => "DQN + PER".into(),
        other => other.into(),
    }
}

/// Sort key putting the paper's worlds first, in its order.
pub fn world_order(world: &str) -> (usize, String) {
    let i = PAPER_WORLDS
        .iter()
        .position(|w| w.world == world)
        .unwrap_or(PAPER_WORLDS.len());
    (i, world.to_string())
}

/// Sort key putting Pro-Dueling first, then DQN, then the rest by name.
pub fn algorithm_order(algorithm: &str) -> (usize, String) {
    let i = ["pro_dueling", "dqn", "dueling", "per"]
        .iter()
        .position(|a| *a == algorithm)
        .unwrap_or(4);
    (i, algorithm.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lookups() {
        assert_eq!(paper_steps("mixed2", "dqn"), Some(337));
        assert_eq!(paper_steps("discrete", "pro_dueling"), Some(235));
        assert_eq!(paper_steps("discrete", "per"), None);
        assert_eq!(paper_metres("corridor", "dqn"), Some(8.563));
        assert_eq!(paper_steps("nowhere", "dqn"), None);
        let mut w = vec!["zzz", "mixed1", "discrete"];
        w.sort_by_key(|x| world_order(x));
        assert_eq!(w, vec!["discrete", "mixed1", "zzz"]);
    }
}
