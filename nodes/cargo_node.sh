# Shared by the node wrappers in this folder (sourced, not run): execs the
# cargo binary named in $1 from the profile in PRO_DUELING_PROFILE (default
# release), or fails with one line if it was not built.
#
# Why wrappers: roslaunch finds `type="sim_node"` by walking the whole package
# folder for an executable of that name, and with target/debug and
# target/release both present it would pick one silently. Cargo binaries are
# therefore named pd_<node> (never a node name), and the committed wrapper
# nodes/<node> is the only executable roslaunch can find.
pd_exec_cargo_bin() {
  bin_name="$1"
  shift
  pkg="$(cd "$(dirname "$0")/.." && pwd)"
  profile="${PRO_DUELING_PROFILE:-release}"
  bin="$pkg/target/$profile/$bin_name"
  if [ ! -x "$bin" ]; then
    echo "$(basename "$0"): $bin is missing: run scripts/setup.sh (PRO_DUELING_PROFILE=debug uses target/debug)" >&2
    exit 1
  fi
  exec "$bin" "$@"
}
