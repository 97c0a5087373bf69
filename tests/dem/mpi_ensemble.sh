#!/bin/sh
# Same seed, same profiles: dem-layer ensemble on 1 process and
# under mpirun -np 2 must write byte-identical profile files.
# usage: mpi_ensemble.sh DEM_LAYER MPIEXEC
set -eu
exe=$1
mpiexec=$2
work=$(mktemp -d /tmp/test_dem_mpi.XXXXXX)
trap 'rm -rf "$work"' EXIT
args="ensemble --protocol RL --grains 100 --alpha 5 --theta -20,20 --positions 2 --realizations 3 --seed 4 --threads 1 --out ens"
mkdir "$work/a" "$work/b"
(cd "$work/a" && "$exe" $args >/dev/null 2>&1)
(cd "$work/b" && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 \
  "$mpiexec" --oversubscribe -np 2 "$exe" $args >/dev/null 2>&1)
for f in "$work/a/ens/"profile_theta*.csv; do
  name=$(basename "$f")
  cmp "$f" "$work/b/ens/$name" || { echo "differs: $name"; exit 1; }
done
ls "$work/a/ens/"profile_theta*.csv >/dev/null
echo "identical profiles with one process and with mpirun -np 2"
