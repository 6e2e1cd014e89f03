#!/bin/sh
# Writes every kind of plot mechnet draws, as PNG, into target/plots/ for a person to look at:
# Bode plots of the bundled quarter and half cars (several vehicles, one frequency, frequencies
# out of order) and time histories. Run from the workspace root after `cargo build`.
set -eu
mechnet=${MECHNET:-target/debug/mechnet}
out=target/plots
mkdir -p "$out"
"$mechnet" analyze networks/fsae.mnet --vehicle base_quarter --vehicle parallel_quarter \
    --vehicle series_quarter --plot "$out/bode-quarter.png" > /dev/null
"$mechnet" analyze networks/fsae.mnet --vehicle base_roll --vehicle parallel_roll --plot "$out/bode-half.png" > /dev/null
"$mechnet" analyze networks/fsae.mnet --vehicle base_quarter --response zr:zs --hz 3 --plot "$out/bode-one-frequency.png" > /dev/null
"$mechnet" analyze networks/fsae.mnet --vehicle base_quarter --response zr:zs --hz 10,1,5 --plot "$out/bode-unordered.png" > /dev/null
"$mechnet" simulate networks/fsae.mnet --vehicle base_quarter --vehicle series_quarter --road hump \
    --plot "$out/time-quarter.png" > /dev/null
"$mechnet" simulate networks/fsae.mnet --vehicle base_roll --vehicle parallel_roll --road roll_hump \
    --plot "$out/time-half.png" > /dev/null
echo "plots written to $out/"
