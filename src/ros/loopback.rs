//! Loopback by default. rosrust listens (XML-RPC slave, topics, services)
//! on the address it advertises when that is `localhost` or `127.*`, and on
//! every interface (0.0.0.0) otherwise; with neither `ROS_HOSTNAME` nor
//! `ROS_IP` set it advertises the machine's hostname, so a node started
//! without `scripts/env.sh` would be reachable from the whole network. Our
//! nodes call [`loopback_unless_configured`] before `rosrust::init`: with no
//! address chosen (no `ROS_HOSTNAME`, no `ROS_IP`, no `__hostname:=` or
//! `__ip:=` argument) they set `ROS_HOSTNAME=localhost`. To open a node to
//! the network (remote rviz), set `ROS_HOSTNAME` or `ROS_IP` to an address the
//! other machine can reach.

/// What to set `ROS_HOSTNAME` to, given the process's arguments and whether
/// `ROS_HOSTNAME` / `ROS_IP` are set: `Some("localhost")` when nothing
/// chose an address.
pub fn default_hostname<S: AsRef<str>>(args: &[S], hostname_set: bool, ip_set: bool) -> Option<&'static str> {
    let chosen_by_args = args
        .iter()
        .any(|a| a.as_ref().starts_with("__hostname:=") || a.as_ref().starts_with("__ip:="));
    (!chosen_by_args && !hostname_set && !ip_set).then_some("localhost")
}

/// Sets `ROS_HOSTNAME=localhost` when nothing chose an address (see the
/// module docs). Call at the start of `main`, before any thread exists.
/// Returns whether it did.
pub fn loopback_unless_configured() -> bool {
    let args: Vec<String> = std::env::args().collect();
    let set = |k: &str| std::env::var_os(k).is_some_and(|v| !v.is_empty());
    match default_hostname(&args, set("ROS_HOSTNAME"), set("ROS_IP")) {
        Some(h) => {
            std::env::set_var("ROS_HOSTNAME", h);
            true
        }
        None => false,
    }
}

#[cfg(test)]
mod tests {
    use super::default_hostname;

    #[test]
    fn loopback_only_when_nothing_chose_an_address() {
        let none: [&str; 0] = [];
        assert_eq!(default_hostname(&none, false, false), Some("localhost"));
        assert_eq!(default_hostname(&none, true, false), None);
        assert_eq!(default_hostname(&none, false, true), None);
        assert_eq!(default_hostname(&["node", "__ip:=10.0.0.2"], false, false), None);
        assert_eq!(default_hostname(&["node", "__hostname:=robot"], false, false), None);
        assert_eq!(default_hostname(&["node", "__name:=sim"], false, false), Some("localhost"));
    }
}
