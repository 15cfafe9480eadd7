# SPDX-License-Identifier: BSD-3-Clause
# tools/scripts/cli.sh - the command line the shell programs share (sourced):
# --help prints the usage on stdout and exits 0; --version prints
# "NAME X.Y.Z" (include/vigil/version.h); an unknown or malformed option is
# named on one line of stderr, "NAME: MESSAGE", the usage follows, exit 2.
#
# For a program two directories below the top of the tree (tools/plot/,
# host_sim/scripts/):
#
#   CLI_NAME=plot_sim.sh CLI_USAGE="usage: plot_sim.sh OUTDIR"
#   . "$(dirname "$0")/../../tools/scripts/cli.sh"
#   for a in "$@"; do cli_common "$a"; done
cli_root=$(dirname "$0")/../..
# cli_usage STATUS: the usage on stdout (0) or stderr, then exit
cli_usage() {
  if [ "$1" -eq 0 ]; then printf '%s\n' "$CLI_USAGE"; else printf '%s\n' "$CLI_USAGE" >&2; fi
  exit "$1"
}
# cli_bad MESSAGE: what is wrong with the command line, then the usage, exit 2
cli_bad() {
  echo "$CLI_NAME: $*" >&2
  cli_usage 2
}
cli_version() {
  v=$(awk '$1 == "#define" && $2 ~ /^VIGIL_VERSION_(MAJOR|MINOR|PATCH)$/ { v = v s $3; s = "." }
    END { print v }' "$cli_root/include/vigil/version.h" 2>/dev/null)
  echo "$CLI_NAME ${v:-unknown}"
  exit 0
}
# cli_common ARG: --help, -h and --version
cli_common() {
  case $1 in
    --help|-h) cli_usage 0 ;;
    --version) cli_version ;;
  esac
}
# cli_uint NAME VALUE: VALUE is an unsigned integer, else a usage error
cli_uint() {
  case $2 in ''|*[!0-9]*) cli_bad "$1 '$2': expected an unsigned integer" ;; esac
}
# cli_pos NAME VALUE: VALUE is a positive number (seconds), else a usage error
cli_pos() {
  awk -v x="$2" 'BEGIN { exit !(x ~ /^([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/ && x + 0 > 0) }' ||
    cli_bad "$1 '$2': expected a positive number"
}
