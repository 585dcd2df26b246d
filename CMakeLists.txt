# pro_dueling as a catkin package: `catkin_make` (or `catkin build`) builds the
# Rust binaries with cargo (release) and puts the nodes where rosrun and
# roslaunch look first: devel/lib/pro_dueling/ in a devel space,
# lib/pro_dueling/ when installed (`catkin_make install`), with the launch
# files, configuration, robot, worlds, models and rviz views under
# share/pro_dueling/. The rostests are registered for `catkin_make run_tests`.
#
# Outside a workspace nothing here is needed: scripts/setup.sh runs cargo
# directly and nodes/ holds wrappers that exec target/release/pd_*.
#
# Options:
#   -DPRO_DUELING_CARGO_TARGET_DIR=DIR  cargo's target folder (default: a
#       folder in this package's build space; give the checkout's `target` to
#       share one build with scripts/setup.sh)
#   -DPRO_DUELING_CARGO=PATH  the cargo to run (default: cargo on PATH, else
#       ~/.cargo/bin/cargo)
cmake_minimum_required(VERSION 3.0.2)
project(pro_dueling)

# The message packages in package.xml are build dependencies because
# rosrust_msg generates Rust types from their .msg files (Debian's ros-*-msgs
# packages, under /usr/share) at build time; none of their CMake targets is
# used, and their CMake configs come only with the C++ -dev packages, which
# the package does not need. Hence no COMPONENTS here.
#catkin_lint: ignore unconfigured_build_depend
find_package(catkin REQUIRED)
# The Python package pro_dueling (python/pro_dueling: the gymnasium
# environment and the learner's state and reward), from setup.py; it must
# come before catkin_package().
catkin_python_setup()
catkin_package()

# nodes/ and scripts/ are for source checkouts (nodes/ execs
# target/release/pd_*; the install space gets the binaries themselves).
#catkin_lint: ignore uninstalled_script
# rustup installs cargo in ~/.cargo/bin, which a build started from a login
# shell without it on PATH would miss.
#catkin_lint: ignore_once env_var
find_program(PRO_DUELING_CARGO cargo PATHS "$ENV{HOME}/.cargo/bin")
if(NOT PRO_DUELING_CARGO)
  message(FATAL_ERROR "pro_dueling: cargo not found on PATH or in ~/.cargo/bin; install Rust (https://rustup.rs) or pass -DPRO_DUELING_CARGO=/path/to/cargo")
endif()
set(PRO_DUELING_CARGO_TARGET_DIR "${CMAKE_CURRENT_BINARY_DIR}/cargo" CACHE PATH "cargo's target folder for pro_dueling")
set(_pd_bin_dir "${PRO_DUELING_CARGO_TARGET_DIR}/release")

# Cargo binary -> the node name roslaunch and rosrun know it by.
set(_pd_nodes
  pd_sim_node sim_node
  pd_train_node train_node
  pd_navigate_node navigate_node
  pd_report report_node
  pd_train_sim pd_train_sim)

set(_pd_devel_bin "${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION}")
set(_pd_copy_commands)
set(_pd_node_names)
list(LENGTH _pd_nodes _pd_n)
math(EXPR _pd_last "${_pd_n} - 1")
foreach(_i RANGE 0 ${_pd_last} 2)
  math(EXPR _j "${_i} + 1")
  list(GET _pd_nodes ${_i} _cargo_name)
  list(GET _pd_nodes ${_j} _node_name)
  list(APPEND _pd_node_names ${_node_name})
  list(APPEND _pd_copy_commands
    COMMAND ${CMAKE_COMMAND} -E copy_if_different "${_pd_bin_dir}/${_cargo_name}" "${_pd_devel_bin}/${_node_name}")
  # Built by the cargo target below, so not there at configure time.
  #catkin_lint: ignore_once missing_file
  install(PROGRAMS "${_pd_bin_dir}/${_cargo_name}"
    DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
    RENAME ${_node_name})
endforeach()

# cargo by the package's real path: a workspace usually holds a symlink to
# the checkout (src/pro_dueling -> ...), and cargo keys its fingerprints on
# the manifest's path as given, so the symlinked path would rebuild the
# crate (every binary, 20+ minutes here) in a target folder shared with a
# build from the checkout.
get_filename_component(_pd_source_dir "${PROJECT_SOURCE_DIR}" REALPATH)

# cargo decides what is out of date, so the target always runs (a no-op
# build takes about a second). The message generator (rosrust_msg) reads
# Debian's definitions from /usr and ours from msg_defs/ (.cargo/config.toml).
# The variables a sourced workspace changes and build scripts watch
# (rosrust_msg: CMAKE_PREFIX_PATH, ROS_PACKAGE_PATH; pkg-config users such as
# the font crates: PKG_CONFIG_PATH) are pinned to what a plain `cargo build`
# in a Debian shell sees: a change would rebuild rosrust_msg, the font stack
# and everything after them.
add_custom_target(pro_dueling_cargo ALL
  COMMAND ${CMAKE_COMMAND} -E env --unset=ROS_PACKAGE_PATH --unset=PKG_CONFIG_PATH CMAKE_PREFIX_PATH=/usr
    CARGO_TARGET_DIR=${PRO_DUELING_CARGO_TARGET_DIR}
    ${PRO_DUELING_CARGO} build --release --bins --manifest-path "${_pd_source_dir}/Cargo.toml"
  COMMAND ${CMAKE_COMMAND} -E make_directory "${_pd_devel_bin}"
  ${_pd_copy_commands}
  WORKING_DIRECTORY "${_pd_source_dir}"
  COMMENT "pro_dueling: cargo build --release; nodes ${_pd_node_names} in ${_pd_devel_bin}"
  VERBATIM)

# gazebo_msgs for Python (Debian has no Gazebo, so no gazebo_msgs module):
# generated with genpy from msg_defs/gazebo_msgs into the devel space's Python
# folder, which devel/setup.bash puts on PYTHONPATH, and installed beside it.
set(_pd_python_dir "${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_PYTHON_DESTINATION}")
add_custom_target(pro_dueling_gazebo_msgs_py ALL
  COMMAND ${PYTHON_EXECUTABLE} "${PROJECT_SOURCE_DIR}/scripts/gen_gazebo_msgs.py" "${_pd_python_dir}"
  COMMENT "pro_dueling: gazebo_msgs for Python in ${_pd_python_dir}"
  VERBATIM)
# (Generated at build time, in the devel space.)
#catkin_lint: ignore_once missing_file external_directory
install(DIRECTORY "${_pd_python_dir}/gazebo_msgs"
  DESTINATION ${CATKIN_GLOBAL_PYTHON_DESTINATION})

install(DIRECTORY config launch models msg_defs rviz urdf worlds
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  file(GLOB _pd_rostests RELATIVE "${PROJECT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}/tests/*.test")
  foreach(_t ${_pd_rostests})
    add_rostest(${_t} DEPENDENCIES pro_dueling_cargo)
  endforeach()
endif()
