// The process_* figures that Prometheus client libraries export for their own process, under
// the same names, read from /proc for this process:
//
//   process_cpu_seconds_total      counter  user + system CPU time
//   process_resident_memory_bytes  gauge    resident set size
//   process_virtual_memory_bytes   gauge    virtual memory size
//   process_start_time_seconds     gauge    start time, seconds since the Unix epoch
//   process_open_fds, process_max_fds  gauge  open file descriptors and their limit
//
// Linux only. Thread-safe (reads files, keeps no state).
#ifndef MOTIONQ_SERVER_METRICS_PROCESS_METRICS_H_
#define MOTIONQ_SERVER_METRICS_PROCESS_METRICS_H_

#include <cstdint>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "server/metrics/prometheus_text.h"

namespace motionq::server::metrics {

struct ProcessFigures {
  double cpu_seconds = 0;
  std::uint64_t resident_bytes = 0;
  std::uint64_t virtual_bytes = 0;
  double start_time_seconds = 0;
  std::uint64_t open_fds = 0;
  std::uint64_t max_fds = 0;
};

// From /proc/self/stat, /proc/stat (boot time), /proc/self/fd and the RLIMIT_NOFILE limit.
// INTERNAL naming the file when one cannot be read or parsed.
absl::StatusOr<ProcessFigures> ReadProcessFigures();

// The figures of /proc/<pid>/stat's text (fields after the command name), given the clock
// tick rate, the page size and the boot time: what ReadProcessFigures parses. INVALID_ARGUMENT
// for text with too few fields.
absl::StatusOr<ProcessFigures> ParseProcStat(absl::string_view stat, long ticks_per_second,
                                             long page_bytes, double boot_time_seconds);

// Appends the families above; when the figures cannot be read, appends nothing (a scrape
// still answers with every other family).
void RenderProcessMetrics(PrometheusText& page);

}  // namespace motionq::server::metrics

#endif  // MOTIONQ_SERVER_METRICS_PROCESS_METRICS_H_
