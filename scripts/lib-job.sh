# Sourced by the benchmark scripts: `measure_job URL AUTH RECORDING_ID SERVER_PID` submits an assessment of
# the stored recording and prints the time from POST to done and the server's peak RSS during the job
# (VmHWM, reset first through /proc/PID/clear_refs so an upload's own peak does not count). It also sets
# JOB_ID, JOB_STATUS, JOB_S (POST -> done, s), JOB_IDLE_MIB and JOB_PEAK_MIB for the caller's own table.
measure_job() {
  local url=$1 auth=$2 rec=$3 pid=$4 start end aid status="" rss_idle
  rss() { awk -v k="$1" '$1 == k":" { printf "%.0f", $2 / 1024 }' "/proc/$pid/status"; }
  # The server hands freed memory back within two seconds (src/main.rs): the idle figure is after that.
  sleep 3
  echo 5 > "/proc/$pid/clear_refs"
  rss_idle=$(rss VmRSS)
  start=$(date +%s.%N)
  aid=$(curl -sS --fail-with-body -H "$auth" -H "Content-Type: application/json" -d "{\"recording_id\":\"$rec\"}" \
    "$url/api/v1/assessments" | grep -o '"id":"[^"]*"' | head -n 1 | cut -d '"' -f 4)
  for _ in $(seq 1 6000); do
    status=$(curl -sS -H "$auth" "$url/api/v1/assessments/$aid" | grep -o '"status":"[a-z]*"' | head -n 1)
    case "$status" in *done*|*failed*) break ;; esac
    sleep 0.05
  done
  end=$(date +%s.%N)
  JOB_ID=$aid
  JOB_STATUS=$status
  JOB_S=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.2f", b - a }')
  JOB_IDLE_MIB=$rss_idle
  JOB_PEAK_MIB=$(rss VmHWM)
  echo "job: $status, POST -> done $JOB_S s; server RSS before it ${rss_idle} MiB, peak during it $JOB_PEAK_MIB MiB"
}
