# Sourced by the top-level scripts: runs named steps and prints how long each took.
step_times=()
step() {
  local name=$1
  shift
  local start=$SECONDS
  echo "==> $name"
  "$@"
  step_times+=("$(printf '%-34s %5ds' "$name" $((SECONDS - start)))")
}
print_step_times() {
  echo "==> time per step"
  printf '    %s\n' "${step_times[@]}"
}
