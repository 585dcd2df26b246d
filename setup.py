# The Python package pro_dueling (python/pro_dueling), for catkin:
# CMakeLists.txt's catkin_python_setup() installs it into the devel and
# install spaces. Not meant to be run by hand (pip): from a checkout,
# `source scripts/env.sh` puts python/ on PYTHONPATH instead.
from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup(**generate_distutils_setup(packages=["pro_dueling"], package_dir={"": "python"}))
