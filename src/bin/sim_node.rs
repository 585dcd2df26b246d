//! The simulator node (cargo binary `pd_sim_node`; roslaunch starts it through
//! the wrapper `nodes/sim_node`). See `pro_dueling::ros::sim_node`.

fn main() {
    if let Err(e) = pro_dueling::ros::sim_node::run() {
        // One line naming the file or parameter and the problem.
        eprintln!("sim_node: {e}");
        std::process::exit(1);
    }
}
