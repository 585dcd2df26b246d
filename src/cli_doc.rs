//! Keeps a command-line tool's usage block (its module docs) and its
//! `--help` in step: each tool's unit tests call [`check`] with its clap
//! parser type and its own source.

use clap::{Arg, Command, CommandFactory};
use std::collections::BTreeSet;

/// The `--long` options of `cmd` and of its subcommands, without clap's
/// own `--help` and `--version` and without hidden ones.
pub fn long_options(cmd: &Command) -> BTreeSet<String> {
    let mut names = BTreeSet::new();
    for arg in own_args(cmd) {
        names.extend(arg.get_long().map(str::to_string));
    }
    for sub in cmd.get_subcommands() {
        names.extend(long_options(sub));
    }
    names
}

/// The `--long` names written in the `//!` lines of a Rust source file,
/// without cargo's own (`cargo run --release --bin X -- ...`: those before
/// the `--` that ends cargo's arguments).
pub fn documented_options(source: &str) -> BTreeSet<String> {
    let mut names = BTreeSet::new();
    for line in source.lines().filter_map(|l| l.trim_start().strip_prefix("//!")) {
        let mut cargo = false;
        for word in line.split_whitespace() {
            match word.trim_matches(|c: char| "`[(".contains(c)) {
                "cargo" => cargo = true,
                "--" => cargo = false,
                _ if cargo => {}
                w => names.extend(long_names(w)),
            }
        }
    }
    names
}

/// The `--name`s in one word (`[--steps`, `--out=DIR`, `(--quick:`).
fn long_names(word: &str) -> impl Iterator<Item = String> + '_ {
    word.match_indices("--").filter_map(move |(i, _)| {
        let rest = &word[i + 2..];
        let name = rest.split(|c: char| !(c.is_ascii_alphanumeric() || c == '-')).next().unwrap_or("");
        let name = name.trim_end_matches('-');
        name.starts_with(|c: char| c.is_ascii_alphabetic()).then(|| name.to_string())
    })
}

fn own_args(cmd: &Command) -> impl Iterator<Item = &Arg> {
    cmd.get_arguments()
        .filter(|a| !a.is_hide_set() && !matches!(a.get_id().as_str(), "help" | "version"))
}

/// What is wrong with `cmd`'s help against the usage block in `source`:
/// options the block leaves out or names without their existing, options
/// (and subcommands) without a one-line help, and options that take a
/// value, are optional and show no default (`[default: ...]`, from clap or
/// written in the help). Empty when all is well.
pub fn problems(cmd: &Command, source: &str) -> Vec<String> {
    let known = long_options(cmd);
    let documented = documented_options(source);
    let mut found: Vec<String> = known
        .difference(&documented)
        .map(|o| format!("--{o} is missing from the module docs"))
        .collect();
    let stale = documented.difference(&known).filter(|o| !matches!(o.as_str(), "help" | "version"));
    found.extend(stale.map(|o| format!("the module docs name --{o}, which is no option")));
    help_problems(cmd, cmd.get_name(), &mut found);
    found
}

fn help_problems(cmd: &Command, path: &str, found: &mut Vec<String>) {
    for arg in own_args(cmd) {
        let name = arg.get_long().map_or_else(|| arg.get_id().to_string(), |l| format!("--{l}"));
        let help = arg.get_help().map(ToString::to_string).unwrap_or_default();
        if help.trim().is_empty() || help.contains('\n') {
            found.push(format!("{path} {name}: needs a one-line help"));
        }
        let shows_default = !arg.get_default_values().is_empty() || help.contains("[default: ");
        let optional_value = arg.get_long().is_some() && arg.get_action().takes_values() && !arg.is_required_set();
        if optional_value && !shows_default {
            found.push(format!("{path} {name}: its help shows no default"));
        }
    }
    for sub in cmd.get_subcommands() {
        if sub.get_about().is_none() {
            found.push(format!("{path} {}: needs an about line", sub.get_name()));
        }
        help_problems(sub, &format!("{path} {}", sub.get_name()), found);
    }
}

/// Panics with every [`problems`] entry.
pub fn check_command(cmd: &Command, source: &str) {
    let found = problems(cmd, source);
    assert!(found.is_empty(), "{}:\n  {}", cmd.get_name(), found.join("\n  "));
}

/// The whole test of a tool's command line: clap's own consistency checks
/// (`Command::debug_assert`) on `C`'s command, then [`check_command`]
/// against the usage block in `source` (the tool's source, through
/// `include_str!`).
pub fn check<C: CommandFactory>(source: &str) {
    C::command().debug_assert();
    check_command(&C::command(), source);
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::ArgAction;

    fn tool() -> Command {
        Command::new("tool")
            .arg(Arg::new("steps").long("steps").help("Steps").default_value("10"))
            .arg(Arg::new("out").long("out").help("Output file [default: stdout]"))
            .arg(Arg::new("quick").long("quick").help("Fewer repetitions").action(ArgAction::SetTrue))
            .subcommand(Command::new("run").about("Runs").arg(Arg::new("seed").long("seed").help("Seed").required(true)))
    }

    #[test]
    fn documented_options_reads_only_module_docs() {
        let src = "//! `tool [--steps N] [--out FILE]`, see --quick.\n// --hidden\nfn f() {} // --nope\n//! a -- b, --2x, --seed-.\n\
                   //! `cargo run --release --bin tool -- --world W`, `cargo test --lib`";
        let names: Vec<_> = documented_options(src).into_iter().collect();
        assert_eq!(names, ["out", "quick", "seed", "steps", "world"]);
    }

    #[test]
    fn a_complete_usage_block_passes() {
        check_command(&tool(), "//! tool [--steps N] [--out FILE] [--quick]\n//! tool run --seed S; tool --help");
    }

    #[test]
    fn finds_missing_stale_and_undefaulted_options() {
        let cmd = tool().arg(Arg::new("world").long("world").help("World"));
        let found = problems(&cmd, "//! tool [--steps N] [--out FILE] [--quick] [--sed S] [--world W]");
        assert_eq!(
            found,
            [
                "--seed is missing from the module docs",
                "the module docs name --sed, which is no option",
                "tool --world: its help shows no default",
            ]
        );
    }
}
