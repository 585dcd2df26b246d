//! The navigation node (cargo binary `pd_navigate_node`; roslaunch starts it
//! through the wrapper `nodes/navigate_node`). See `pro_dueling::ros::navigate`.

fn main() {
    if let Err(e) = pro_dueling::ros::navigate::run() {
        // One line naming the file or parameter and the problem.
        eprintln!("navigate_node: {e}");
        std::process::exit(1);
    }
}
