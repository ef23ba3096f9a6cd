# figure_scripts_env.sh, sourced by the scripts that print the docs' figures and tables
# (doc_figures.sh, label_table.sh) with their own arguments: where the program and the test
# data are, and a scratch folder $work removed on exit.
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=${1:-$root/build/bin/animate3d}
meshes=${TEST_MESHES_DIR:-$root/build/test-data/meshes}
models=${ASSIMP_MODELS_DIR:-/usr/share/assimp/models}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
