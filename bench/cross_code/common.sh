# Sourced by run.sh and drum/run_drum.sh: the checks and settings both share.
#   cross_code_setup NAME GRAINBRIDGE   exits 77 without LIGGGHTS, 2 without the program;
#                                       sets gb (absolute when given as a path) and python
#   liggghts_in DIR INPUT NAME          runs one LIGGGHTS input in DIR, single-threaded under nice
cross_code_setup() {
  if ! command -v liggghts >/dev/null 2>&1; then
    echo "skipped: LIGGGHTS (Debian package liggghts) is not installed"
    exit 77
  fi
  gb=$2
  if ! command -v "$gb" >/dev/null 2>&1; then
    echo "$1: grainbridge program '$gb' not found (give it as the first argument)" >&2
    exit 2
  fi
  case "$gb" in */*) gb=$(realpath "$gb") ;; esac  # cases run from their own directories
  python=${PYTHON:-/usr/bin/python3}
  export OMP_NUM_THREADS=1 GRAINBRIDGE_SNAPSHOT_FSYNC=0
}

liggghts_in() {
  (cd "$1" && nice -n 10 liggghts -in "$2" -log "$3.log" -echo none -screen none) ||
    { echo "LIGGGHTS failed on $1/$2, see $1/$3.log" >&2; exit 1; }
}
