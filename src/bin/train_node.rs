//! The training node (cargo binary `pd_train_node`; roslaunch starts it
//! through the wrapper `nodes/train_node`). See `pro_dueling::ros::train_node`.

fn main() {
    if let Err(e) = pro_dueling::ros::train_node::run() {
        // One line naming the file or parameter and the problem.
        eprintln!("train_node: {e:#}");
        std::process::exit(1);
    }
}
